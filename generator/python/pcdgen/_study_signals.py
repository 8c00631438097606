"""SIGINT, SIGTERM and SIGHUP as a clean end of `pcdgen robustness` (docs/robustness.md, "Exit
codes"): the signal becomes an exception in the main thread, so that every context manager runs
(the Dask cluster stopped, its workers ended, the temporary directories removed) and the study
exits with 128 + the signal, having written nothing.

An exception can arrive at any bytecode, and some moments must not be cut: while a LocalCluster is
being built it belongs to nobody yet (an exception there leaves its workers running and writing
into a directory already removed), and a cleanup cut halfway leaves half a directory. Code that
must finish runs inside `deferred()`: a signal that arrives there is kept and raised as it ends.
Only main() installs the handlers; a program that imports pcdgen.robustness keeps its own.
"""

import contextlib
import signal

SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
_state = {"deferring": 0, "pending": None}


class Terminated(KeyboardInterrupt):
    """The study was asked to stop by `signum`. A KeyboardInterrupt, so that code which catches
    Exception does not swallow it and Dask treats it as it treats Ctrl-C."""

    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


def _handler(signum, frame):
    # One signal is enough: the cleanup it starts is not cut short by a second one (the command
    # line passes the signal to the whole process group, and Ctrl-C may come twice).
    for other in SIGNALS:
        signal.signal(other, signal.SIG_IGN)
    if _state["deferring"]:
        _state["pending"] = signum
        return
    raise Terminated(signum)


def install():
    """The handlers, in the main thread; a signal that is ignored (nohup's SIGHUP) stays ignored."""
    for signum in SIGNALS:
        if signal.getsignal(signum) is not signal.SIG_IGN:
            signal.signal(signum, _handler)


@contextlib.contextmanager
def deferred():
    """Runs its block to the end; a signal that arrived meanwhile is raised as it leaves."""
    _state["deferring"] += 1
    try:
        yield
    finally:
        _state["deferring"] -= 1
        if not _state["deferring"] and _state["pending"] is not None:
            signum, _state["pending"] = _state["pending"], None
            raise Terminated(signum)
