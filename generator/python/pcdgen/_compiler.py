"""Running the C++ compiler for compile(): its words and identity, and a run that leaves nothing
behind when the caller is interrupted (KeyboardInterrupt) or terminated (SIGTERM, SIGHUP)."""

import contextlib
import os
import signal
import subprocess
import threading

from . import _cli


class CompileError(_cli.PcdgenError):
    """The compiler failed on the extension, or could not be run; `log` holds its output, `argv` the command."""

    def __init__(self, argv, log, problem=None):
        self.argv = list(argv)
        self.log = log
        super().__init__(problem or "compiling the Python extension failed: %s\n%s" % (" ".join(argv), log))


class NoSpaceError(CompileError):
    """The compiler ran out of disk space (in TMPDIR or the cache entry): the machine's state, not a
    fault of the spec or of pcdgen, so the command line reports it as an output error (exit 1)."""


def failed(argv, log):
    """The CompileError of a compiler that exited non-zero with `log`."""
    if "No space left on device" in log:
        import tempfile

        return NoSpaceError(argv, log, "no space left on device while compiling the Python extension (the compiler "
                                       "writes to its temporary directory, %s, and to the cache entry)"
                            % tempfile.gettempdir())
    return CompileError(argv, log)


def words():
    # $CXX split at white space, no shell (as `pcdgen simulate` does, docs/cli.md).
    return (os.environ.get("CXX") or "").split() or ["c++"]


def _cannot_run(cxx, argv, reason):
    return CompileError(argv, "", "cannot run the compiler '%s' (set CXX to choose another): %s"
                        % (" ".join(cxx), reason))


def identity(cxx):
    """What identifies the compiler beyond its name: `--version` changes with an upgrade."""
    argv = cxx + ["--version"]
    try:
        r = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, timeout=60)
    except OSError as e:
        raise _cannot_run(cxx, argv, e.strerror or str(e)) from None
    except subprocess.TimeoutExpired:
        raise _cannot_run(cxx, argv, "'--version' did not answer within 60 s") from None
    return b"%d\n" % r.returncode + r.stdout


def run(cxx, argv, log_path):
    """Runs the compiler with its output in `log_path`; returns its exit status. The compiler runs
    in a session of its own, and whatever ends this call early (an exception, KeyboardInterrupt,
    SIGTERM through terminating_as_exception) kills its whole process group (the driver, cc1plus,
    as) and waits for it: a compiler must not outlive the build it writes into."""
    log = os.open(log_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_CLOEXEC | os.O_NOFOLLOW, 0o600)
    try:
        try:
            process = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=log, stderr=log,
                                       start_new_session=True)
        except OSError as e:
            raise _cannot_run(cxx, argv, e.strerror or str(e)) from None
        try:
            return process.wait()
        finally:
            if process.returncode is None:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(process.pid, signal.SIGKILL)
                while True:  # a second Ctrl-C must not leave it unwaited for
                    try:
                        process.wait()
                        break
                    except KeyboardInterrupt:
                        continue
    finally:
        os.close(log)


class _Terminated(BaseException):
    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


@contextlib.contextmanager
def terminating_as_exception():
    """While the block runs, SIGTERM and SIGHUP (where they would end the process at once) raise
    an exception instead, so that the block's cleanup runs; afterwards the signal is raised again
    with its default action, and the process ends by it as it would have. Python handles signals in
    its main thread only: elsewhere the block runs unchanged (a terminated process then leaves its
    compiler running)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {}

    def handler(signum, frame):
        raise _Terminated(signum)

    for signum in (signal.SIGTERM, signal.SIGHUP):
        if signal.getsignal(signum) == signal.SIG_DFL:
            previous[signum] = signal.signal(signum, handler)
    try:
        yield
    except _Terminated as t:
        for signum, old in previous.items():
            signal.signal(signum, old)
        previous = {}
        signal.raise_signal(t.signum)
        raise  # only if the signal is blocked in this thread
    finally:
        for signum, old in previous.items():
            signal.signal(signum, old)
