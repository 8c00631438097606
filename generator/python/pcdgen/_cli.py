"""analyse() and generate(): the pcdgen command line run with an argument vector (never a shell),
its errors raised as CliError with the command line's own messages."""

import collections
import json
import os
import re
import subprocess
import tempfile

from . import _locations
from ._errors import PcdgenError

Diagnostic = collections.namedtuple("Diagnostic", "file line column message")
Diagnostic.__doc__ = "One error of the command line: `file:line:column: error: message` (line, column may be None)."

_LOCATED = re.compile(r"^(.*):(\d+):(\d+): error: (.*)$")
_UNLOCATED = re.compile(r"^(.*?): error: (.*)$")


class CliError(PcdgenError):
    """The pcdgen command line failed. `stderr` is its message, `diagnostics` the parsed errors
    (file, line, column, message), `returncode` its exit code (docs/cli.md) and `argv` the command."""

    def __init__(self, argv, returncode, stderr):
        self.argv = list(argv)
        self.returncode = returncode
        self.stderr = stderr
        self.diagnostics = parse_diagnostics(stderr)
        text = stderr.strip() or "pcdgen exited with code %d" % returncode
        super().__init__(text)


def parse_diagnostics(stderr):
    out = []
    for line in stderr.splitlines():
        m = _LOCATED.match(line)
        if m:
            out.append(Diagnostic(m.group(1), int(m.group(2)), int(m.group(3)), m.group(4)))
            continue
        m = _UNLOCATED.match(line)
        if m:
            out.append(Diagnostic(m.group(1), None, None, m.group(2)))
    return out


def _path_argument(path):
    # Absolute, so that no argument can begin with '-' and be read as an option.
    return os.path.abspath(os.fspath(path))


def _number(name, value, whole=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (whole and not isinstance(value, int)):
        raise TypeError("%s must be %s, got %r" % (name, "an integer" if whole else "a number", value))
    return str(value) if isinstance(value, int) else repr(float(value))


def run(arguments, env=None):
    """Runs pcdgen with `arguments` (a list of strings); returns its standard output, raises CliError."""
    try:
        argv = [_locations.cli_binary()] + list(arguments)
        r = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, env=env)
    except OSError as e:  # no binary, or one that cannot be run: the module's own error, not OSError
        raise PcdgenError("cannot run the pcdgen command line: %s (set PCDGEN to build/pcdgen)"
                          % (e.strerror or e)) from None
    stdout = r.stdout.decode("utf-8", "replace")
    if r.returncode != 0:
        raise CliError(argv, r.returncode, r.stderr.decode("utf-8", "replace"))
    return stdout


def _budget_arguments(time_budget, memory_limit):
    out = []
    if time_budget is not None:
        out += ["--time-budget", _number("time_budget", time_budget)]
    if memory_limit is not None:
        # A size such as "2G", or a number of bytes.
        size = memory_limit if isinstance(memory_limit, str) else _number("memory_limit", memory_limit, whole=True)
        out += ["--memory-limit", size]
    return out


def analyse(spec_path, *, samples=None, normalize=False, design=None, singular_timeout=None, time_budget=None,
            memory_limit=None):
    """`pcdgen analyze SPEC --json`: the JSON report (docs/report-format.md) as a dict.

    design: None for the command line's default, True/False for --design/--no-design."""
    arguments = ["analyze", _path_argument(spec_path)]
    if samples is not None:
        arguments += ["--samples", _number("samples", samples, whole=True)]
    if normalize:
        arguments.append("--normalize")
    if design is not None:
        arguments.append("--design" if design else "--no-design")
    if singular_timeout is not None:
        arguments += ["--singular-timeout", _number("singular_timeout", singular_timeout)]
    arguments += _budget_arguments(time_budget, memory_limit)
    with tempfile.TemporaryDirectory(prefix="pcdgen-analyse-") as tmp:
        report = os.path.join(tmp, "report.json")
        run(arguments + ["--json", report, "-q"])
        with open(report, encoding="utf-8") as f:
            return json.load(f)


analyze = analyse


def generate(spec_path, out_dir, *, allow_geometric_phase=False, allow_degenerate_basis=False, expect_system=None,
             time_budget=None, memory_limit=None, mujoco_plant=False):
    """`pcdgen generate SPEC -o DIR`: returns the files written (absolute paths). mujoco_plant:
    also the spec's plant block as <system>/<system>_mujoco_plant.hpp (--mujoco-plant)."""
    out = _path_argument(out_dir)
    arguments = ["generate", _path_argument(spec_path), "-o", out]
    if allow_geometric_phase:
        arguments.append("--allow-geometric-phase")
    if allow_degenerate_basis:
        arguments.append("--allow-degenerate-basis")
    if expect_system is not None:
        arguments += ["--expect-system", str(expect_system)]
    if mujoco_plant:
        arguments.append("--mujoco-plant")
    arguments += _budget_arguments(time_budget, memory_limit)
    stdout = run(arguments)
    # One line `DIR/<relative path>` per file; DIR is the argument given, which may itself hold a
    # newline, so each line is cut at that known prefix rather than split first.
    files, prefix, rest = [], out + "/", stdout
    while rest:
        if not rest.startswith(prefix) or "\n" not in rest[len(prefix):]:
            raise PcdgenError("pcdgen generate printed an unexpected list of files: %r" % stdout)
        relative, rest = rest[len(prefix):].split("\n", 1)
        files.append(os.path.join(out, relative))
    return files
