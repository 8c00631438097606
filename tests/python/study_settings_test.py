"""The robustness study's settings, stated once (generator/python/pcdgen/_study_settings.py): the
rerun line of any settings parses back, through the command line's own parser, to the same
settings; every setting has its option in the parser and in docs/robustness.md's table, and the
table names no option the parser lacks; bad values are refused the same way from Python and from
the command line. No compile, no Dask cluster: a second or so."""

import contextlib
import io
import os
import re
import shlex

import pytest

from pcdgen import _study_settings, robustness


def settings_from_command(line):
    words = shlex.split(line)
    assert words[:2] == ["pcdgen", "robustness"], "the rerun line starts %r" % words[:2]
    a = robustness.parser().parse_args(words[2:])
    values = {name: getattr(a, name) for name in _study_settings.NAMES}
    if values["error_option"] is not None:
        values["error_option"] = values["error_option"].replace("-", "_")
    return a.specs, _study_settings.Settings(**values)


# Values that %g would have rounded (0.123456789, 1/3) and every field away from its default.
@pytest.mark.parametrize("keywords", [
    dict(),
    dict(controllers=["pbsc", "pbvc"], errors=[0.3, 0.123456789, 0.0], error_option="param_spread", runs=7,
         seed=2 ** 62 + 3, box_s=1 / 3, box_r=0.25, noise_s=0.0, noise_r=1e-7, velocity_filter=0.0, t_final=12.5,
         dt=1e-3, rate=250.0, shape_tolerance=0.01, paired=False),
], ids=["defaults", "every-field"])
def test_rerun_line_parses_back(keywords):
    given = _study_settings.from_keywords(keywords)
    option = given.error_option or "inertia_error"
    controllers = given.controllers or ["pbvc"]
    line = _study_settings.rerun_command(given, ["systems/x y.yaml"], option, controllers)
    specs, back = settings_from_command(line)
    assert specs == ["systems/x y.yaml"], "specs back as %r" % specs
    for name in _study_settings.NAMES:
        if not _study_settings.Settings.__dataclass_fields__[name].metadata["rerun"]:
            continue
        want = {"error_option": option, "controllers": controllers}.get(name, getattr(given, name))
        assert getattr(back, name) == want, "%s: %r in, %r back from %r" % (name, want, getattr(back, name), line)


def test_every_setting_in_the_parser_and_the_docs(source_dir):
    parser = robustness.parser()
    parser_options = {o for action in parser._actions for o in action.option_strings if o.startswith("--")}
    with open(os.path.join(source_dir, "docs", "robustness.md"), encoding="utf-8") as f:
        documented = set(re.findall(r"`(--[a-z-]+)`", "".join(l for l in f if l.startswith("| `--"))))
    for field in _study_settings.Settings.__dataclass_fields__.values():
        assert field.metadata["option"] in parser_options, "%s has no option in the parser" % field.name
        assert field.metadata["option"] in documented, "%s is not in docs/robustness.md" % field.metadata["option"]
    assert not documented - parser_options, \
        "docs/robustness.md documents %s, which the parser does not have" % sorted(documented - parser_options)
    assert not parser_options - documented - {"--help"}, \
        "the parser has %s, which docs/robustness.md does not document" % sorted(parser_options - documented - {"--help"})


# The same bad values refused from Python (StudyError) and by the command line (its message, exit 1).
@pytest.mark.parametrize("keywords, option, message", [
    (dict(runs=0), ["--runs", "0"], "runs must be a whole number"),
    (dict(errors=[1.5]), ["--errors", "1.5"], "must be below 1"),
    (dict(seed=-1), ["--seed", "-1"], "seed must be a whole number"),
], ids=["runs", "errors", "seed"])
def test_bad_values_refused_alike(keywords, option, message):
    with pytest.raises(robustness.StudyError) as e:
        _study_settings.from_keywords(keywords)
    assert message in str(e.value), "%r: %s" % (keywords, e.value)
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = robustness.main(["systems/vertical_coin.yaml"] + option + ["-q"])
    assert code == 1 and message in err.getvalue(), "%s: exit %r, %r" % (" ".join(option), code, err.getvalue())


def test_unknown_keyword_refused():
    with pytest.raises(TypeError) as e:
        robustness.run_study(["x.yaml"], bogus=1)
    assert "bogus" in str(e.value), str(e.value)


def test_nan_option_is_a_usage_error():
    with contextlib.redirect_stderr(io.StringIO()), pytest.raises(SystemExit) as e:
        robustness.parser().parse_args(["x.yaml", "--box-s", "nan"])
    assert e.value.code == 2, "--box-s nan: exit %r, not 2 (usage)" % e.value.code
