"""The Dask client of a robustness study (docs/robustness.md, "Dask, and a cluster"): on a local
cluster the study starts and owns, or on an existing one the user names.

The local cluster is reachable only with this study's credentials. A LocalCluster listens on TCP
ports of the loopback, which every local user can find in /proc/net/tcp; without authentication
any of them could connect a Client and run code as the study's user. So the scheduler, the
nannies, the workers and the client speak TLS with a certificate made for this study alone
(Security.temporary: a self-signed key pair held in memory, never in a file we write), and both
ends require it: a peer without that certificate is refused at the handshake. The scheduler's
and the workers' HTTP servers, which Dask always starts and which TLS does not cover, serve no
route and are stopped as soon as the cluster is up, so no listener of the study answers anything
but a TLS handshake with its key.
"""

import contextlib
import logging
import os
import re
import socket
import tempfile

from . import _locations, _study_signals


class ClusterError(Exception):
    """The cluster cannot be used: a malformed or unreachable scheduler, no TLS configuration for a
    tls:// one, a local cluster that does not start."""


# tcp:// or tls://, a host name, an IPv4 address or a bracketed IPv6 one, and a port: the shapes a
# Dask scheduler has. Anything else (inproc://, ucx://, a bare name) is refused before connecting.
_ADDRESS = re.compile(r"^(tcp|tls)://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9](?:[A-Za-z0-9.-]{0,251}[A-Za-z0-9])?):(\d{1,5})$")
CONNECT_TIMEOUT = "10s"  # long enough for a scheduler across a network, short enough to fail at once


WORKER_START_TIMEOUT = "60s"  # a worker process starts in 1 to 3 s, more on a loaded machine


def _one_line(e):
    return " ".join(str(e).split()) or type(e).__name__


def _seconds(text):
    return float(text.rstrip("s"))


def check_scheduler_address(address):
    """Refuses an address that is not tcp://HOST:PORT or tls://HOST:PORT (PORT 1 to 65535), and a
    tls:// one without the TLS configuration it needs; returns the Security to connect with."""
    m = _ADDRESS.match(address) if isinstance(address, str) else None
    if not m or not 1 <= int(m.group(3)) <= 65535:
        raise ClusterError("--scheduler %r: not a Dask scheduler address tcp://HOST:PORT or tls://HOST:PORT"
                           % (address,))
    if m.group(1) == "tcp":
        return None
    # A tls:// scheduler needs the user's certificates, from Dask's configuration
    # (distributed.comm.tls.*); without them Dask fails deep inside the connection.
    try:
        from distributed.security import Security
    except ImportError:
        return None  # reported where the client is made
    security = Security()
    if not (security.tls_ca_file and security.tls_client_cert):
        raise ClusterError("--scheduler %s: a tls:// scheduler needs Dask's TLS configuration "
                           "(distributed.comm.tls.ca-file, .client.cert and .client.key; docs/robustness.md)"
                           % address)
    return security


def check_scheduler(address):
    """check_scheduler_address, and a scheduler that accepts a TCP connection: a refused one fails
    here at once (before the specs are compiled), where Dask would retry until its timeout."""
    security = check_scheduler_address(address)
    host, port = address.split("://", 1)[1].rsplit(":", 1)
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=_seconds(CONNECT_TIMEOUT)).close()
    except OSError as e:
        raise ClusterError("--scheduler %s: cannot connect: %s" % (address, e.strerror or e))
    return security


def usable_cores():
    """The cores this process may run on (its affinity mask), else the machine's."""
    try:
        return len(os.sched_getaffinity(0)) or 1
    except (AttributeError, OSError):
        return os.cpu_count() or 1


@contextlib.contextmanager
def _environment(**values):
    saved = {k: os.environ.get(k) for k in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _connect(distributed, address, **kwargs):
    """distributed.Client(address), its failures as one ClusterError line."""
    try:
        return distributed.Client(address, timeout=CONNECT_TIMEOUT, **kwargs)
    except Exception as e:  # OSError, asyncio's TimeoutError, a CommClosedError, a TLS ValueError...
        raise ClusterError("--scheduler %s: cannot connect: %s" % (address, _one_line(e)))


def _stop_http(dask_worker=None, dask_scheduler=None):
    # Run in each worker (client.run) and in the scheduler: the HTTP server serves nothing the study
    # needs, and a listener that answers nothing is safer than one that answers 404.
    server = dask_worker if dask_worker is not None else dask_scheduler
    if getattr(server, "http_server", None) is not None:
        server.http_server.stop()


def _leave_signals_to_the_study():
    # Run in each worker process (client.run, in its main thread). Ctrl-C, and the command line
    # passing SIGTERM or SIGHUP on, reach the whole process group; a worker that died of it would
    # leave the study's cleanup (robustness.main) to wait on a nanny that restarts it. The study
    # stops its workers itself; if it is killed outright, Dask ends them when their parent is gone.
    import signal
    import threading

    if threading.current_thread() is threading.main_thread():
        for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            signal.signal(signum, signal.SIG_IGN)


@contextlib.contextmanager
def client(workers, scheduler):
    """A Dask client: on the cluster at `scheduler`, or on a LocalCluster of `workers` processes
    (all cores by default), one thread each (a run holds its core; one run per process keeps a
    worker's memory and timing simple). Raises ClusterError when it cannot be had."""
    try:
        from dask import distributed
    except ImportError as e:
        raise ClusterError("Dask is missing (%s): install Debian's python3-distributed (scripts/install-deps.sh)" % e)

    if scheduler is not None:
        security = check_scheduler(scheduler)
        with _connect(distributed, scheduler, **({"security": security} if security else {})) as c:
            yield c
        return
    try:
        security = distributed.security.Security.temporary()
    except ImportError as e:
        raise ClusterError("the local cluster's TLS needs python3-cryptography (scripts/install-deps.sh): %s" % e)
    package = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    path = os.environ.get("PYTHONPATH")
    import dask

    stack = contextlib.ExitStack()
    try:
        # Built to the end, or not at all, before a signal may stop the study (_study_signals).
        with _study_signals.deferred():
            # `space` is private (mkdtemp: 0700) and holds everything the cluster writes: the
            # workers' directories and, through TMPDIR, their temporaries, among them the
            # short-lived files into which Dask puts the key to load it into an SSL context. The
            # worker processes import pcdgen and run the same command line as this process.
            space = stack.enter_context(tempfile.TemporaryDirectory(prefix="pcdgen-dask-"))
            stack.enter_context(_environment(PYTHONPATH=package + (os.pathsep + path if path else ""),
                                             PCDGEN=_locations.cli_binary(), TMPDIR=space))
            stack.enter_context(dask.config.set({"distributed.scheduler.http.routes": [],
                                                 "distributed.worker.http.routes": []}))
            try:
                # No worker yet: building the cluster is quick, and from the moment the stack
                # holds it, a signal may stop the study at any point, the stack stopping it.
                cluster = stack.enter_context(distributed.LocalCluster(
                    n_workers=0, threads_per_worker=1, processes=True, host="127.0.0.1",
                    protocol="tls://", security=security, scheduler_port=0, dashboard_address=None,
                    # the HTTP servers on free ports of the loopback (not 8787, nor every
                    # interface, where a worker's would go by default) until they are stopped below
                    scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}, worker_dashboard_address="127.0.0.1:0",
                    silence_logs=logging.CRITICAL, local_directory=space))
            except Exception as e:
                raise ClusterError("the local Dask cluster did not start: %s" % _one_line(e))
            c = stack.enter_context(distributed.Client(cluster, security=security))
        count = workers or usable_cores()
        cluster.scale(count)
        try:
            c.wait_for_workers(count, timeout=WORKER_START_TIMEOUT)
        except Exception as e:  # a worker that cannot start (no space, no memory) is retried until then
            raise ClusterError("the local Dask cluster's %d worker(s) did not start within %s: %s"
                               % (count, WORKER_START_TIMEOUT, _one_line(e)))
        c.run(_leave_signals_to_the_study)
        c.run(_stop_http)
        c.run_on_scheduler(_stop_http)
        yield c
    finally:
        with _study_signals.deferred():
            stack.close()
