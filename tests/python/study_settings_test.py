"""The robustness study's settings, stated once (generator/python/pcdgen/_study_settings.py): the
rerun line of any settings parses back, through the command line's own parser, to the same
settings; every setting has its option in the parser and in docs/robustness.md's table, and the
table names no option the parser lacks; bad values are refused the same way from Python and from
the command line. No compile, no Dask cluster: a second or so."""

import argparse
import contextlib
import io
import os
import re
import shlex
import sys

from pcdgen import _study_settings, robustness

SOURCE = os.environ.get("PCDGEN_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL: " + message)


def settings_from_command(line):
    words = shlex.split(line)
    check(words[:2] == ["pcdgen", "robustness"], "the rerun line starts %r" % words[:2])
    a = robustness.parser().parse_args(words[2:])
    values = {name: getattr(a, name) for name in _study_settings.NAMES}
    if values["error_option"] is not None:
        values["error_option"] = values["error_option"].replace("-", "_")
    return a.specs, _study_settings.Settings(**values)


# Values that %g would have rounded (0.123456789, 1/3) and every field away from its default.
cases = [
    dict(),
    dict(controllers=["pbsc", "pbvc"], errors=[0.3, 0.123456789, 0.0], error_option="param_spread", runs=7,
         seed=2 ** 62 + 3, box_s=1 / 3, box_r=0.25, noise_s=0.0, noise_r=1e-7, velocity_filter=0.0, t_final=12.5,
         dt=1e-3, rate=250.0, shape_tolerance=0.01, paired=False),
]
for keywords in cases:
    given = _study_settings.from_keywords(keywords)
    option = given.error_option or "inertia_error"
    controllers = given.controllers or ["pbvc"]
    line = _study_settings.rerun_command(given, ["systems/x y.yaml"], option, controllers)
    specs, back = settings_from_command(line)
    check(specs == ["systems/x y.yaml"], "specs back as %r" % specs)
    for name in _study_settings.NAMES:
        if not _study_settings.Settings.__dataclass_fields__[name].metadata["rerun"]:
            continue
        want = {"error_option": option, "controllers": controllers}.get(name, getattr(given, name))
        check(getattr(back, name) == want, "%s: %r in, %r back from %r" % (name, want, getattr(back, name), line))

# Every setting an option of the parser and a row of docs/robustness.md's table, and the reverse.
parser = robustness.parser()
parser_options = {o for action in parser._actions for o in action.option_strings if o.startswith("--")}
with open(os.path.join(SOURCE, "docs", "robustness.md"), encoding="utf-8") as f:
    documented = set(re.findall(r"`(--[a-z-]+)`", "".join(l for l in f if l.startswith("| `--"))))
for field in _study_settings.Settings.__dataclass_fields__.values():
    check(field.metadata["option"] in parser_options, "%s has no option in the parser" % field.name)
    check(field.metadata["option"] in documented, "%s is not in docs/robustness.md" % field.metadata["option"])
for o in documented - parser_options:
    check(False, "docs/robustness.md documents %s, which the parser does not have" % o)
for o in parser_options - documented - {"--help"}:
    check(False, "the parser has %s, which docs/robustness.md does not document" % o)

# The same bad values refused from Python (StudyError) and by the command line (its message, exit 1).
for keywords, option, message in ((dict(runs=0), ["--runs", "0"], "runs must be a whole number"),
                                  (dict(errors=[1.5]), ["--errors", "1.5"], "must be below 1"),
                                  (dict(seed=-1), ["--seed", "-1"], "seed must be a whole number")):
    try:
        _study_settings.from_keywords(keywords)
        check(False, "%r accepted" % keywords)
    except robustness.StudyError as e:
        check(message in str(e), "%r: %s" % (keywords, e))
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = robustness.main(["systems/vertical_coin.yaml"] + option + ["-q"])
    check(code == 1 and message in err.getvalue(), "%s: exit %r, %r" % (" ".join(option), code, err.getvalue()))
try:
    robustness.run_study(["x.yaml"], bogus=1)
    check(False, "an unknown keyword accepted")
except TypeError as e:
    check("bogus" in str(e), str(e))
with contextlib.redirect_stderr(io.StringIO()):
    try:
        parser.parse_args(["x.yaml", "--box-s", "nan"])
        check(False, "--box-s nan accepted")
    except SystemExit as e:
        check(e.code == 2, "--box-s nan: exit %r, not 2 (usage)" % e.code)

print("study settings: %d failures" % len(failures))
sys.exit(1 if failures else 0)
