"""The robustness study's local Dask cluster admits no one but the study (docs/robustness.md,
"Dask, and a cluster"; generator/python/pcdgen/_study_cluster.py).

A LocalCluster listens on loopback TCP ports that every local user can read from /proc/net/tcp;
without authentication any of them can connect a Client and run a function as the study's user.
This test starts the study's cluster of two workers (the context manager the study itself uses),
finds every TCP port that the process tree listens on (from /proc, as an attacker would, and
beside it the scheduler's own list of addresses), and then, for each port:

  - a Dask connection over plain tcp:// must not complete its handshake (a Client on the
    scheduler's port, which could submit a function, must fail);
  - a tls:// connection with another temporary certificate must be refused;
  - an HTTP GET must get no HTTP answer (the HTTP servers Dask starts are stopped);

as root, the plain and foreign-TLS clients are tried a second time as the user nobody; meanwhile
the study's own client still runs a function on both workers. The worker processes must not hold
the key in their environment or command line, and the cluster's directory is private (0700).

Environment: PYTHONPATH (the package), PCDGEN (build/pcdgen). Skips only when NumPy, pybind11
or Dask is missing.
"""

import os
import socket
import stat
import subprocess
import sys
import tempfile
import threading
import types

import pytest

pytest.importorskip("numpy", reason="python3-numpy")
pytest.importorskip("pybind11", reason="python3-pybind11")
pytest.importorskip("dask.distributed", reason="python3-distributed")

from pcdgen import _study_cluster  # noqa: E402

TIMEOUT = 3  # seconds for each attempt: a TLS server waits for a handshake that never comes


def tree(root):
    """root and all its descendants' pids."""
    children = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open("/proc/%s/stat" % entry) as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                continue
            children.setdefault(ppid, []).append(int(entry))
    out, todo = [], [root]
    while todo:
        pid = todo.pop()
        out.append(pid)
        todo.extend(children.get(pid, []))
    return out


def listening_ports(pids):
    """The TCP ports in LISTEN state whose sockets belong to `pids` (/proc/net/tcp{,6} and fds)."""
    inodes = set()
    for pid in pids:
        try:
            for fd in os.listdir("/proc/%d/fd" % pid):
                try:
                    target = os.readlink("/proc/%d/fd/%s" % (pid, fd))
                except OSError:
                    continue
                if target.startswith("socket:["):
                    inodes.add(target[8:-1])
        except OSError:
            pass
    ports = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            with open(table) as f:
                lines = f.readlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            if fields[3] == "0A" and fields[9] in inodes:  # 0A: LISTEN
                address, port = fields[1].rsplit(":", 1)
                ports.add((address, int(port, 16)))
    return ports


ATTACK = r"""
import os, sys
from dask import distributed
from distributed.comm import connect
from distributed.security import Security
port, timeout = int(sys.argv[1]), float(sys.argv[2])
results = []
async def main():
    for name, address, kwargs in (("plain", "tcp://127.0.0.1:%d" % port, {}),
                                  ("foreign-tls", "tls://127.0.0.1:%d" % port,
                                   Security.temporary().get_connection_args("client"))):
        try:
            comm = await connect(address, timeout=timeout, **kwargs)
        except Exception as e:
            results.append("%s refused (%s)" % (name, type(e).__name__))
            continue
        await comm.write({"op": "identity", "reply": True})
        try:
            reply = await comm.read()
            results.append("%s ANSWERED %r" % (name, str(reply)[:80]))
        except Exception as e:
            results.append("%s connected, then closed (%s)" % (name, type(e).__name__))
        await comm.close()
import asyncio
asyncio.run(main())
print("; ".join(results))
"""

SUBMIT = r"""
import os, sys
from dask import distributed
from distributed.security import Security
# tls:// with a certificate of its own (not the study's), tcp:// with none
security = Security.temporary() if sys.argv[1].startswith("tls://") else None
try:
    with distributed.Client(sys.argv[1], timeout=sys.argv[2] + "s", security=security) as c:
        print("RAN", c.submit(os.getpid).result(timeout=10))
except Exception as e:
    print("refused (%s)" % type(e).__name__)
"""


def http_answers(port):
    """The first bytes of an answer to an HTTP GET, or None."""
    with socket.create_connection(("127.0.0.1", port), timeout=TIMEOUT) as s:
        s.sendall(b"GET /json/identity.json HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n")
        try:
            data = s.recv(64)
        except (socket.timeout, ConnectionError):
            return None
        return data if data.startswith(b"HTTP/") else None



@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """The study's cluster of two workers, started with a fresh TMPDIR: the cluster's directory must
    be made there, private, and be gone afterwards (the last test stops the cluster)."""
    tmp = str(tmp_path_factory.mktemp("study-security"))
    os.chmod(tmp, 0o755)  # the user nobody runs the attacks from its own cwd, but needs nothing here
    saved_tmpdir = os.environ.get("TMPDIR")
    os.environ["TMPDIR"] = tmp
    tempfile.tempdir = None
    context = _study_cluster.client(2, None)
    c = types.SimpleNamespace(tmp=tmp, client=context.__enter__(), open=True)

    def close():
        if c.open:
            c.open = False
            context.__exit__(None, None, None)

    c.close = close
    try:
        c.info = c.client.scheduler_info()
        c.pids = tree(os.getpid())
        c.ports = listening_ports(c.pids)
        print("listening: %s" % sorted(c.ports))
        c.scheduler_port = int(c.info["address"].rsplit(":", 1)[1])
        c.as_nobody = os.geteuid() == 0 and subprocess.run(["runuser", "-u", "nobody", "--", "true"],
                                                            capture_output=True).returncode == 0
        if not c.as_nobody:
            print("note: not root (or no runuser): the attacks run as this user only")
        yield c
    finally:
        close()
        if saved_tmpdir is None:
            os.environ.pop("TMPDIR", None)
        else:
            os.environ["TMPDIR"] = saved_tmpdir
        tempfile.tempdir = None


def users(cluster):
    return [[]] + ([["runuser", "-u", "nobody", "--"]] if cluster.as_nobody else [])


def test_two_workers_all_over_tls(cluster):
    info = cluster.info
    assert len(info["workers"]) == 2, "the cluster has %d workers, not 2" % len(info["workers"])
    assert info["address"].startswith("tls://"), "the scheduler is at %s, not tls://" % info["address"]
    assert all(w.startswith("tls://") for w in info["workers"]), "a worker without TLS: %r" % list(info["workers"])


def test_listeners_on_the_loopback_only(cluster):
    assert all(a in ("0100007F", "00000000000000000000000001000000") for a, _ in cluster.ports), \
        "a listener beyond the loopback: %r" % sorted(cluster.ports)


def test_the_schedulers_addresses_are_among_the_ports(cluster):
    known = {int(a.rsplit(":", 1)[1]) for a in [cluster.info["address"]] + list(cluster.info["workers"])}
    assert known <= {p for _, p in cluster.ports}, "the scheduler's addresses %r are not among %r" % (known,
                                                                                                   cluster.ports)


def test_the_clusters_directory_is_private(cluster):
    spaces = [n for n in os.listdir(cluster.tmp) if n.startswith("pcdgen-dask-")]
    assert len(spaces) == 1, "not one pcdgen-dask-* directory in TMPDIR: %r" % os.listdir(cluster.tmp)
    for n in spaces:
        mode = stat.S_IMODE(os.stat(os.path.join(cluster.tmp, n)).st_mode)
        assert mode == 0o700, "%s is mode %o, not 0700" % (n, mode)


def test_no_key_in_the_workers_environment_or_command_line(cluster):
    for pid in cluster.pids[1:]:
        for part in ("environ", "cmdline"):
            try:
                with open("/proc/%d/%s" % (pid, part), "rb") as f:
                    text = f.read()
            except OSError:
                continue
            assert b"PRIVATE KEY" not in text and b"BEGIN CERTIFICATE" not in text, \
                "process %d carries the key or certificate in its %s" % (pid, part)


def run_all(targets):
    """Runs the attacks at once (each waits seconds for a handshake that never comes): their failures."""
    failures, lock = [], threading.Lock()

    def run(target, args):
        message = target(*args)
        with lock:
            failures.extend(message)

    threads = [threading.Thread(target=run, args=t) for t in targets]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return failures


def test_every_port_refuses_a_client_without_the_certificate(cluster):
    """Plain tcp:// and tls:// with another certificate fail their handshake on every port, as this
    user and (as root) as nobody; no port answers HTTP."""

    def attack(prefix, port):
        r = subprocess.run(prefix + [sys.executable, "-c", ATTACK, str(port), str(TIMEOUT)], capture_output=True,
                           text=True, timeout=60, cwd="/", env=dict(os.environ, HOME="/nonexistent"))
        who = "nobody" if prefix else "this user"
        print("%s, port %d: %s" % (who, port, r.stdout.strip() or r.stderr.strip()[-200:]))
        failures = []
        if not (r.returncode == 0 and "ANSWERED" not in r.stdout
                and r.stdout.count("refused") + r.stdout.count("connected, then closed") == 2):
            failures.append("%s, port %d: a client without the study's certificate got through: %s %s"
                            % (who, port, r.stdout.strip(), r.stderr.strip()[-300:]))
        http = http_answers(port)
        if http is not None:
            failures.append("port %d answers HTTP: %r" % (port, http))
        return failures

    assert cluster.ports, "no listening port found"
    failures = run_all([(attack, (u, p)) for u in users(cluster) for _, p in sorted(cluster.ports)])
    assert not failures, "\n".join(failures)


def test_no_client_without_the_certificate_runs_a_function(cluster):
    def submit(prefix, protocol):
        r = subprocess.run(prefix + [sys.executable, "-c", SUBMIT, "%s://127.0.0.1:%d" % (protocol,
                                                                                       cluster.scheduler_port),
                                     str(TIMEOUT)], capture_output=True, text=True, timeout=60, cwd="/",
                           env=dict(os.environ, HOME="/nonexistent"))
        who = "nobody" if prefix else "this user"
        print("%s, a %s:// client submitting to the scheduler: %s" % (who, protocol, r.stdout.strip()))
        if "RAN" not in r.stdout and "refused" in r.stdout:
            return []
        return ["%s: a %s:// client without the certificate ran a function on the study's cluster: %s %s"
                % (who, protocol, r.stdout.strip(), r.stderr.strip()[-300:])]

    failures = run_all([(submit, (u, proto)) for u in users(cluster) for proto in ("tcp", "tls")])
    assert not failures, "\n".join(failures)


def test_the_studys_own_client_is_not_locked_out(cluster):
    ran = cluster.client.run(os.getpid)
    assert len(ran) == 2, "the study's client reached %d workers, not 2" % len(ran)


def test_nothing_left_in_tmpdir_after_the_cluster_stops(cluster):
    """Last: stops the cluster."""
    cluster.close()
    assert os.listdir(cluster.tmp) == [], "left in TMPDIR after the cluster stopped: %r" % os.listdir(cluster.tmp)
