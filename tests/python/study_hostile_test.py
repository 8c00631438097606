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

Environment (tests/python/CMakeLists.txt): PYTHONPATH, PCDGEN, PCDGEN_SOURCE_DIR. Exit 77 (skip)
only when NumPy, pybind11 or Dask is missing.
"""

import os
import signal
import stat
import subprocess
import sys
import tempfile
import threading
import time

try:
    import numpy  # noqa: F401
    import pybind11  # noqa: F401
    from dask import distributed  # noqa: F401
except ImportError as e:
    print("skipped: %s" % e)
    sys.exit(77)

import pcdgen
from pcdgen import _study_output

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL: " + message)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def output_contract(work):
    out = os.path.join(work, "contract")
    elsewhere = os.path.join(work, "elsewhere")
    os.makedirs(out)
    os.makedirs(elsewhere)
    files = {"runs.csv": b"runs\n", "cells.csv": b"cells\n", "cells.md": b"md\n", "summary.json": b"{}\n"}

    # A symbolic link is followed (the link stays, its target is replaced); a dangling one makes
    # its target; a FIFO is written in place; a replaced file keeps its mode.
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
    try:
        _study_output.install(out, files)
    except _study_output.OutputError as e:
        check(False, "install refused the links and the FIFO: %s" % e)
        os.open(os.path.join(out, "cells.md"), os.O_WRONLY | os.O_NONBLOCK)  # let the reader go
    reader.join(10)
    check(os.path.islink(os.path.join(out, "runs.csv")), "runs.csv: the symbolic link was replaced by a file")
    check(read(os.path.join(elsewhere, "runs.csv")) == b"runs\n", "runs.csv: the link's target was not written")
    check(os.path.islink(os.path.join(out, "cells.csv")) and os.path.isfile(os.path.join(elsewhere, "new.csv"))
          and read(os.path.join(elsewhere, "new.csv")) == b"cells\n", "cells.csv: the dangling link's target not made")
    check(stat.S_ISFIFO(os.lstat(os.path.join(out, "cells.md")).st_mode), "cells.md: the FIFO was replaced")
    check(got == [b"md\n"], "cells.md: the FIFO's reader got %r" % got)
    check(stat.S_IMODE(os.stat(os.path.join(out, "summary.json")).st_mode) == 0o640,
          "summary.json: mode %o, not the file's 0640" % stat.S_IMODE(os.stat(os.path.join(out, "summary.json")).st_mode))
    check(not [n for n in os.listdir(out) + os.listdir(elsewhere) if n.startswith(".pcdgen")], "a temporary left")

    # A hard-linked file is refused, and nothing is replaced.
    out2 = os.path.join(work, "hardlink")
    os.makedirs(out2)
    for name in files:
        with open(os.path.join(out2, name), "wb") as f:
            f.write(b"old")
    os.link(os.path.join(out2, "summary.json"), os.path.join(work, "other-name"))
    try:
        _study_output.install(out2, files)
        check(False, "a hard-linked summary.json was written (the links split or written through)")
    except _study_output.OutputError as e:
        check("summary.json: error: has 2 hard links" in str(e), "hard link: %s" % e)
    check(all(read(os.path.join(out2, n)) == b"old" for n in files), "hard link: a file was replaced all the same")
    check(os.stat(os.path.join(work, "other-name")).st_nlink == 2, "hard link: the links were split")

    # Two names of one file (a link to a sibling output) are refused, nothing written.
    out3 = os.path.join(work, "same")
    os.makedirs(out3)
    os.symlink("runs.csv", os.path.join(out3, "cells.csv"))
    try:
        _study_output.install(out3, files)
        check(False, "cells.csv -> runs.csv accepted: one file written twice")
    except _study_output.OutputError as e:
        check("cells.csv: error: is the same file as" in str(e), "same file: %s" % e)
    check(sorted(os.listdir(out3)) == ["cells.csv"], "same file: written: %r" % os.listdir(out3))


def bad_options(work, coin, pcdgen_binary):
    a_file = os.path.join(work, "a-file")
    with open(a_file, "w") as f:
        f.write("x")
    linked = os.path.join(work, "linked")
    os.makedirs(linked)
    with open(os.path.join(linked, "runs.csv"), "w") as f:
        f.write("x")
    os.link(os.path.join(linked, "runs.csv"), os.path.join(work, "runs-too"))
    cases = [  # extra arguments, the --out, what stderr must say, whether it is known before compiling
        (["--workers", "100000"], None, "workers must be a whole number from 1 to", True),
        ([], os.path.join(a_file, "sub"), "is not a directory", True),
        ([], a_file, "exists and is not a directory", True),
        ([], linked, "runs.csv: error: has 2 hard links", True),
        (["--scheduler", "nonsense"], None, "not a Dask scheduler address", True),
        (["--scheduler", "inproc://x"], None, "not a Dask scheduler address", True),
        (["--scheduler", "tls://127.0.0.1:1"], None, "needs Dask's TLS configuration", True),
        (["--scheduler", "tcp://127.0.0.1:1"], None, "cannot connect", True),
        (["--t-final", "1e300", "--rate", "100"], None, "more than the limit of 1e+08", True),
        (["--dt", "1e-12"], None, "more than the limit of 1e+08", True),
        (["--t-final", "1e300"], None, "more than the limit of 1e+08", False),  # the spec's dt and rate
        (["--t-final", "1e20"], None, "more than the limit of 1e+08", False),
    ]
    for i, (extra, out, message, early) in enumerate(cases):
        out = out or os.path.join(work, "bad%d" % i)
        before = sorted(os.listdir(work))
        argv = [pcdgen_binary, "robustness", coin, "--controllers", "pbvc", "--errors", "0", "--runs", "1",
                "--out", out] + (extra if "--t-final" in extra else extra + ["--t-final", "0.05"])
        start = time.monotonic()
        r = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=120, cwd=work)
        lines = [l for l in r.stderr.splitlines() if "compiling" not in l]
        label = " ".join(extra + ["--out", os.path.relpath(out, work)])
        print("%s: exit %d in %.1f s: %s" % (label, r.returncode, time.monotonic() - start, r.stderr.strip()[-200:]))
        check(r.returncode == 1, "%s: exit %d, not 1" % (label, r.returncode))
        check(len(lines) == 1 and message in lines[0] and ": error: " in lines[0],
              "%s: not one error line with %r: %r" % (label, message, r.stderr[-600:]))
        check("Traceback" not in r.stderr, "%s: a traceback" % label)
        if early:
            check("compiling" not in r.stderr, "%s: refused only after compiling: %r" % (label, r.stderr[-300:]))
        check(sorted(os.listdir(work)) == before, "%s: something was written: %r" % (
            label, sorted(set(os.listdir(work)) - set(before))))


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


def signals(work, coin, pcdgen_binary):
    study = [coin, "--controllers", "pbvc", "--errors", "0", "--runs", "40", "--t-final", "100", "--batch-size", "1",
             "--workers", "2", "-q"]
    python = [sys.executable, "-P", "-m", "pcdgen.robustness"]
    for n, (command, signum) in enumerate(((python, signal.SIGTERM), (python, signal.SIGHUP),
                                           ([pcdgen_binary, "robustness"], signal.SIGTERM))):
        tmp = os.path.join(work, "tmp%d" % n)
        os.makedirs(tmp)
        out = os.path.join(work, "sig%d" % n)
        label = "%s %s" % (os.path.basename(command[-1]), signal.Signals(signum).name)
        package = os.path.dirname(os.path.dirname(os.path.abspath(pcdgen.__file__)))
        p = subprocess.Popen(command + study + ["--out", out], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, env=dict(os.environ, TMPDIR=tmp, PYTHONPATH=package), cwd=work)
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
            check(False, "%s: the cluster never came up: exit %r, %r" % (label, p.wait(), p.stderr.read()[-500:]))
            continue
        time.sleep(1)
        os.kill(p.pid, signum)
        try:
            _, err = p.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            p.kill()
            _, err = p.communicate()
            check(False, "%s: still running 60 s after the signal" % label)
        err = err.decode("utf-8", "replace")
        print("%s: exit %d: %s" % (label, p.returncode, err.strip()[-200:]))
        # The study exits with 128 + the signal; the command line then ends by the signal itself
        # (docs/cli.md), which a shell also shows as 128 + the signal.
        wanted = -signum if command[0] == pcdgen_binary else 128 + signum
        check(p.returncode == wanted, "%s: exit %d, not %d" % (label, p.returncode, wanted))
        check("interrupted by %s; nothing written" % signal.Signals(signum).name in err,
              "%s: no message that it was interrupted: %r" % (label, err[-300:]))
        check("Traceback" not in err, "%s: a traceback: %r" % (label, err[-500:]))
        time.sleep(0.5)
        check(os.listdir(tmp) == [], "%s: left in TMPDIR: %r" % (label, os.listdir(tmp)))
        left = processes_with(tmp)
        check(left == [], "%s: processes left: %r" % (label, left))
        for pid in left:
            os.kill(pid, signal.SIGKILL)
        check(not os.path.exists(out), "%s: %s was written" % (label, out))


def main():
    source = os.environ.get("PCDGEN_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    coin = os.path.join(source, "systems", "vertical_coin.yaml")
    pcdgen_binary = os.environ["PCDGEN"]
    work = tempfile.mkdtemp(prefix="pcdgen-study-hostile-")
    os.environ["PCDGEN_CACHE_DIR"] = os.path.join(work, "cache")
    start = time.monotonic()
    output_contract(os.path.join(work, "files"))
    print("output contract: %.1f s" % (time.monotonic() - start))
    pcdgen.compile(coin)  # once, for every study below
    print("compiled: %.1f s" % (time.monotonic() - start))
    os.makedirs(os.path.join(work, "options"))
    bad_options(os.path.join(work, "options"), coin, pcdgen_binary)
    print("bad options: %.1f s" % (time.monotonic() - start))
    signals(work, coin, pcdgen_binary)
    print("signals: %.1f s" % (time.monotonic() - start))
    if failures:
        print("%d check(s) failed" % len(failures))
        sys.exit(1)
    subprocess.run(["rm", "-rf", work])
    print("all checks passed")


if __name__ == "__main__":
    main()
