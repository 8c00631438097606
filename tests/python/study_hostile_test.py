"""The robustness study on hostile input (docs/robustness.md): bounds, one-line errors, signals,
and the output contract of the command line.

  - bad values give `pcdgen robustness: error: …` (or `PATH: error: …`), exit 1, no traceback,
    nothing written, and, for what can be known before compiling (an --out under a regular file,
    a hard link in --out, too many workers, a malformed or refused scheduler, too many samples),
    before the first spec is compiled;
  - SIGTERM and SIGHUP to a running study (python3 -m pcdgen.robustness, and pcdgen robustness)
    end it with 128 + the signal, and leave nothing in TMPDIR and no process behind;
  - _study_output.install writes through a symbolic link (the link stays), into a FIFO in place,
    keeps a replaced file's mode, and refuses a hard-linked file and two names of one file, as
    generator/io/output_target.cpp does.

Environment (tests/python/CMakeLists.txt): PYTHONPATH, PCDGEN, PCDGEN_SOURCE_DIR. Skips only when
NumPy, pybind11 or Dask is missing.
"""

import os
import signal
import stat
import subprocess
import sys
import threading
import time

import pytest

pytest.importorskip("numpy", reason="python3-numpy")
pytest.importorskip("pybind11", reason="python3-pybind11")
pytest.importorskip("dask.distributed", reason="python3-distributed")

import pcdgen  # noqa: E402
from pcdgen import _study_output  # noqa: E402

FILES = {"runs.csv": b"runs\n", "cells.csv": b"cells\n", "cells.md": b"md\n", "summary.json": b"{}\n"}


def read(path):
    with open(path, "rb") as f:
        return f.read()


# --- the output contract -------------------------------------------------------------------------------


def test_links_followed_fifo_in_place_mode_kept(tmp_path):
    """A symbolic link is followed (the link stays, its target is replaced); a dangling one makes its
    target; a FIFO is written in place; a replaced file keeps its mode."""
    out, elsewhere = str(tmp_path / "contract"), str(tmp_path / "elsewhere")
    os.makedirs(out)
    os.makedirs(elsewhere)
    with open(os.path.join(elsewhere, "runs.csv"), "wb") as f:
        f.write(b"old")
    os.symlink(os.path.join("..", "elsewhere", "runs.csv"), os.path.join(out, "runs.csv"))
    os.symlink(os.path.join(elsewhere, "new.csv"), os.path.join(out, "cells.csv"))
    os.mkfifo(os.path.join(out, "cells.md"))
    with open(os.path.join(out, "summary.json"), "wb") as f:
        f.write(b"old")
    os.chmod(os.path.join(out, "summary.json"), 0o640)
    got = []
    reader = threading.Thread(target=lambda: got.append(read(os.path.join(out, "cells.md"))))
    reader.start()
    error = None
    try:
        _study_output.install(out, FILES)
    except _study_output.OutputError as e:
        error = e
        os.open(os.path.join(out, "cells.md"), os.O_WRONLY | os.O_NONBLOCK)  # let the reader go
    reader.join(10)
    assert error is None, "install refused the links and the FIFO: %s" % error
    assert os.path.islink(os.path.join(out, "runs.csv")), "runs.csv: the symbolic link was replaced by a file"
    assert read(os.path.join(elsewhere, "runs.csv")) == b"runs\n", "runs.csv: the link's target was not written"
    assert os.path.islink(os.path.join(out, "cells.csv")) and os.path.isfile(os.path.join(elsewhere, "new.csv")) \
        and read(os.path.join(elsewhere, "new.csv")) == b"cells\n", "cells.csv: the dangling link's target not made"
    assert stat.S_ISFIFO(os.lstat(os.path.join(out, "cells.md")).st_mode), "cells.md: the FIFO was replaced"
    assert got == [b"md\n"], "cells.md: the FIFO's reader got %r" % got
    assert stat.S_IMODE(os.stat(os.path.join(out, "summary.json")).st_mode) == 0o640, \
        "summary.json: mode %o, not the file's 0640" % stat.S_IMODE(os.stat(os.path.join(out, "summary.json")).st_mode)
    assert not [n for n in os.listdir(out) + os.listdir(elsewhere) if n.startswith(".pcdgen")], "a temporary left"


def test_hard_linked_file_refused(tmp_path):
    """A hard-linked file is refused, and nothing is replaced."""
    out = str(tmp_path / "hardlink")
    os.makedirs(out)
    for name in FILES:
        with open(os.path.join(out, name), "wb") as f:
            f.write(b"old")
    os.link(os.path.join(out, "summary.json"), str(tmp_path / "other-name"))
    with pytest.raises(_study_output.OutputError) as e:
        _study_output.install(out, FILES)
    assert "summary.json: error: has 2 hard links" in str(e.value), "hard link: %s" % e.value
    assert all(read(os.path.join(out, n)) == b"old" for n in FILES), "hard link: a file was replaced all the same"
    assert os.stat(str(tmp_path / "other-name")).st_nlink == 2, "hard link: the links were split"


def test_two_names_of_one_file_refused(tmp_path):
    """A link to a sibling output is refused, nothing written."""
    out = str(tmp_path / "same")
    os.makedirs(out)
    os.symlink("runs.csv", os.path.join(out, "cells.csv"))
    with pytest.raises(_study_output.OutputError) as e:
        _study_output.install(out, FILES)
    assert "cells.csv: error: is the same file as" in str(e.value), "same file: %s" % e.value
    assert sorted(os.listdir(out)) == ["cells.csv"], "same file: written: %r" % os.listdir(out)


# --- bad options: one error line, exit 1, nothing written, before compiling when it can be known ----------


@pytest.fixture(scope="module")
def compiled(private_cache, coin_spec):
    pcdgen.compile(coin_spec)  # once, for every study below
    return coin_spec


@pytest.fixture(scope="module")
def options_dir(tmp_path_factory):
    """A folder with a regular file and a folder whose runs.csv has a second hard link."""
    work = str(tmp_path_factory.mktemp("options"))
    with open(os.path.join(work, "a-file"), "w") as f:
        f.write("x")
    os.makedirs(os.path.join(work, "linked"))
    with open(os.path.join(work, "linked", "runs.csv"), "w") as f:
        f.write("x")
    os.link(os.path.join(work, "linked", "runs.csv"), os.path.join(work, "runs-too"))
    return work


# Extra arguments, the --out, what stderr must say, whether it is known before compiling.
BAD_OPTIONS = [
    (0, ["--workers", "100000"], None, "workers must be a whole number from 1 to", True),
    (1, [], os.path.join("a-file", "sub"), "is not a directory", True),
    (2, [], "a-file", "exists and is not a directory", True),
    (3, [], "linked", "runs.csv: error: has 2 hard links", True),
    (4, ["--scheduler", "nonsense"], None, "not a Dask scheduler address", True),
    (5, ["--scheduler", "inproc://x"], None, "not a Dask scheduler address", True),
    (6, ["--scheduler", "tls://127.0.0.1:1"], None, "needs Dask's TLS configuration", True),
    (7, ["--scheduler", "tcp://127.0.0.1:1"], None, "cannot connect", True),
    (8, ["--t-final", "1e300", "--rate", "100"], None, "more than the limit of 1e+08", True),
    (9, ["--dt", "1e-12"], None, "more than the limit of 1e+08", True),
    (10, ["--t-final", "1e300"], None, "more than the limit of 1e+08", False),  # the spec's dt and rate
    (11, ["--t-final", "1e20"], None, "more than the limit of 1e+08", False),
]


@pytest.mark.parametrize("n, extra, out, message, early", BAD_OPTIONS,
                         ids=[" ".join(e) or "--out " + o for _, e, o, _, _ in BAD_OPTIONS])
def test_bad_option_is_one_error_line(compiled, pcdgen_binary, options_dir, n, extra, out, message, early):
    work = options_dir
    out = os.path.join(work, out or "bad%d" % n)
    before = sorted(os.listdir(work))
    argv = [pcdgen_binary, "robustness", compiled, "--controllers", "pbvc", "--errors", "0", "--runs", "1",
            "--out", out] + (extra if "--t-final" in extra else extra + ["--t-final", "0.05"])
    start = time.monotonic()
    r = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=120, cwd=work)
    lines = [l for l in r.stderr.splitlines() if "compiling" not in l]
    label = " ".join(extra + ["--out", os.path.relpath(out, work)])
    print("%s: exit %d in %.1f s: %s" % (label, r.returncode, time.monotonic() - start, r.stderr.strip()[-200:]))
    assert r.returncode == 1, "%s: exit %d, not 1" % (label, r.returncode)
    assert len(lines) == 1 and message in lines[0] and ": error: " in lines[0], \
        "%s: not one error line with %r: %r" % (label, message, r.stderr[-600:])
    assert "Traceback" not in r.stderr, "%s: a traceback" % label
    if early:
        assert "compiling" not in r.stderr, "%s: refused only after compiling: %r" % (label, r.stderr[-300:])
    assert sorted(os.listdir(work)) == before, "%s: something was written: %r" % (
        label, sorted(set(os.listdir(work)) - set(before)))


# --- signals ---------------------------------------------------------------------------------------------


def processes_with(tmpdir):
    """The processes whose environment names TMPDIR under `tmpdir` (the study's and its workers')."""
    needle = ("TMPDIR=" + tmpdir).encode()
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open("/proc/%s/environ" % entry, "rb") as f:
                    if any(v.startswith(needle) for v in f.read().split(b"\0")):
                        found.append(int(entry))
            except OSError:
                pass
    return found


@pytest.mark.parametrize("via, signum", [("python", signal.SIGTERM), ("python", signal.SIGHUP),
                                         ("pcdgen", signal.SIGTERM)],
                         ids=["python-SIGTERM", "python-SIGHUP", "pcdgen-SIGTERM"])
def test_signal_ends_the_study_cleanly(compiled, pcdgen_binary, tmp_path, via, signum):
    study = [compiled, "--controllers", "pbvc", "--errors", "0", "--runs", "40", "--t-final", "100", "--batch-size",
             "1", "--workers", "2", "-q"]
    command = [sys.executable, "-P", "-m", "pcdgen.robustness"] if via == "python" else [pcdgen_binary, "robustness"]
    tmp = str(tmp_path / "tmp")
    os.makedirs(tmp)
    out = str(tmp_path / "sig")
    label = "%s %s" % (os.path.basename(command[-1]), signal.Signals(signum).name)
    package = os.path.dirname(os.path.dirname(os.path.abspath(pcdgen.__file__)))
    p = subprocess.Popen(command + study + ["--out", out], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, env=dict(os.environ, TMPDIR=tmp, PYTHONPATH=package),
                         cwd=str(tmp_path))
    deadline = time.monotonic() + 120
    up = False
    while time.monotonic() < deadline and p.poll() is None and not up:
        time.sleep(0.1)
        for d in os.listdir(tmp):
            space = os.path.join(tmp, d, "dask-worker-space")
            up = up or (d.startswith("pcdgen-dask-") and os.path.isdir(space)
                        and len([w for w in os.listdir(space) if os.path.isdir(os.path.join(space, w))]) >= 2)
    if not up:
        p.kill()
        pytest.fail("%s: the cluster never came up: exit %r, %r" % (label, p.wait(), p.stderr.read()[-500:]))
    time.sleep(1)
    os.kill(p.pid, signum)
    try:
        _, err = p.communicate(timeout=60)
        stopped = True
    except subprocess.TimeoutExpired:
        p.kill()
        _, err = p.communicate()
        stopped = False
    err = err.decode("utf-8", "replace")
    print("%s: exit %d: %s" % (label, p.returncode, err.strip()[-200:]))
    time.sleep(0.5)
    left = processes_with(tmp)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert stopped, "%s: still running 60 s after the signal" % label
    # The study exits with 128 + the signal; the command line then ends by the signal itself
    # (docs/cli.md), which a shell also shows as 128 + the signal.
    wanted = -signum if via == "pcdgen" else 128 + signum
    assert p.returncode == wanted, "%s: exit %d, not %d" % (label, p.returncode, wanted)
    assert "interrupted by %s; nothing written" % signal.Signals(signum).name in err, \
        "%s: no message that it was interrupted: %r" % (label, err[-300:])
    assert "Traceback" not in err, "%s: a traceback: %r" % (label, err[-500:])
    assert os.listdir(tmp) == [], "%s: left in TMPDIR: %r" % (label, os.listdir(tmp))
    assert left == [], "%s: processes left: %r" % (label, left)
    assert not os.path.exists(out), "%s: %s was written" % (label, out)
