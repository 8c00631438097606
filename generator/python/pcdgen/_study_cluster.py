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
import tempfile

from . import _locations


class ClusterError(Exception):
    """The cluster cannot be used: a malformed or unreachable scheduler, no TLS configuration for a
    tls:// one, a local cluster that does not start."""


# tcp:// or tls://, a host name, an IPv4 address or a bracketed IPv6 one, and a port: the shapes a
# Dask scheduler has. Anything else (inproc://, ucx://, a bare name) is refused before connecting.
_ADDRESS = re.compile(r"^(tcp|tls)://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9](?:[A-Za-z0-9.-]{0,251}[A-Za-z0-9])?):(\d{1,5})$")
CONNECT_TIMEOUT = "10s"  # long enough for a scheduler across a network, short enough to fail at once


def check_scheduler_address(address):
    """Refuses an address that is not tcp://HOST:PORT or tls://HOST:PORT (PORT 1 to 65535)."""
    m = _ADDRESS.match(address) if isinstance(address, str) else None
    if not m or not 1 <= int(m.group(3)) <= 65535:
        raise ClusterError("--scheduler %r: not a Dask scheduler address tcp://HOST:PORT or tls://HOST:PORT"
                           % (address,))
    return m.group(1)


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
        text = " ".join(str(e).split()) or type(e).__name__
        raise ClusterError("--scheduler %s: cannot connect: %s" % (address, text))


def _stop_http(dask_worker=None, dask_scheduler=None):
    # Run in each worker (client.run) and in the scheduler: the HTTP server serves nothing the study
    # needs, and a listener that answers nothing is safer than one that answers 404.
    server = dask_worker if dask_worker is not None else dask_scheduler
    if getattr(server, "http_server", None) is not None:
        server.http_server.stop()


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
        protocol = check_scheduler_address(scheduler)
        kwargs = {}
        if protocol == "tls":
            # A tls:// scheduler needs the user's certificates, from Dask's configuration
            # (distributed.comm.tls.*); without them Dask fails deep inside the connection.
            security = distributed.security.Security()
            if not (security.tls_ca_file and security.tls_client_cert):
                raise ClusterError("--scheduler %s: a tls:// scheduler needs Dask's TLS configuration "
                                   "(distributed.comm.tls.ca-file, .client.cert and .client.key; "
                                   "docs/robustness.md)" % scheduler)
            kwargs["security"] = security
        with _connect(distributed, scheduler, **kwargs) as c:
            yield c
        return
    try:
        security = distributed.security.Security.temporary()
    except ImportError as e:
        raise ClusterError("the local cluster's TLS needs python3-cryptography (scripts/install-deps.sh): %s" % e)
    package = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    path = os.environ.get("PYTHONPATH")
    import dask

    # `space` is private (mkdtemp: 0700) and holds everything the cluster writes: the workers'
    # directories and, through TMPDIR, their temporaries, among them the short-lived files into
    # which Dask puts the key to load it into an SSL context. The worker processes import pcdgen
    # and run the same command line as this process.
    with tempfile.TemporaryDirectory(prefix="pcdgen-dask-") as space, \
            _environment(PYTHONPATH=package + (os.pathsep + path if path else ""), PCDGEN=_locations.cli_binary(),
                         TMPDIR=space), \
            dask.config.set({"distributed.scheduler.http.routes": [], "distributed.worker.http.routes": []}):
        try:
            cluster = distributed.LocalCluster(
                n_workers=workers or usable_cores(), threads_per_worker=1, processes=True, host="127.0.0.1",
                protocol="tls://", security=security, scheduler_port=0, dashboard_address=None,
                # the HTTP servers on free ports of the loopback (not 8787, nor every interface,
                # where a worker's would go by default) until they are stopped below
                scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}, worker_dashboard_address="127.0.0.1:0",
                silence_logs=logging.CRITICAL, local_directory=space)
        except Exception as e:  # a worker that cannot start (no space, no memory) fails deep in Dask
            raise ClusterError("the local Dask cluster did not start: %s" % (" ".join(str(e).split())
                                                                             or type(e).__name__))
        with cluster, distributed.Client(cluster, security=security) as c:
            c.run(_stop_http)
            c.run_on_scheduler(_stop_http)
            yield c
