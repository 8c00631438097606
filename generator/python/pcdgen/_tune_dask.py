"""The Dask side of `pcdgen tune --dask` and `--scheduler ADDRESS` (docs/tuning.md, "On Dask").

pcdgen starts this module once per search and sends it each candidate's rollouts over a Unix
socket in its private (0700) work directory: one connection per request, a JSON line each way.
The client is _study_cluster's, as `pcdgen robustness` makes it: a private LocalCluster that speaks
TLS with a certificate made for it alone (no other local user can connect), or an existing
cluster at a checked tcp:// or tls:// address.

The workers run pcdgen's compiled simulator: its bytes go to them once (scattered), with their
SHA-256, which each worker checks before it writes them, executable by its user only, into a
private directory of its own. A request's runs are split into contiguous blocks of seeds, one
task each; the blocks' Monte Carlo JSON comes back in seed order, as the simulator wrote it, so
pcdgen reads exactly what its own processes would have written.
"""

import argparse
import atexit
import hashlib
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import uuid

from . import _study_cluster

_simulators = {}  # SHA-256 -> the path of that simulator, per worker process


def _simulator(data, sha256):
    path = _simulators.get(sha256)
    if path is None:
        if hashlib.sha256(data).hexdigest() != sha256:
            raise RuntimeError("the simulator's bytes do not have the hash pcdgen sent")
        directory = tempfile.mkdtemp(prefix="pcdgen-tune-simulator-")
        atexit.register(shutil.rmtree, directory, True)
        path = os.path.join(directory, "simulate")
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o700)
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        _simulators[sha256] = path
    return path


def run_block(data, sha256, arguments, first, runs):
    """A Dask task: the simulator's Monte Carlo mode over seeds first … first + runs − 1; its JSON
    text, or {"error": ...} with what the simulator said."""
    path = _simulator(data, sha256)
    with tempfile.TemporaryDirectory(prefix="pcdgen-tune-block-") as work:
        out = os.path.join(work, "block.json")
        argv = [path] + list(arguments) + ["--quiet", "--monte-carlo", str(runs), "--mc-first-seed", str(first),
                                           "--json", out]
        r = subprocess.run(argv, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        if r.returncode != 0:
            return {"error": "the simulator failed on seeds %d to %d (exit %d): %s"
                             % (first, first + runs - 1, r.returncode, r.stderr.decode("utf-8", "replace").strip())}
        with open(out, encoding="utf-8") as f:
            return {"json": f.read()}


def _blocks(first, runs, workers):
    """Contiguous blocks of seeds, a few per worker (a slow one does not hold the rest up)."""
    count = max(1, min(runs, 4 * workers))
    blocks, seed = [], first
    for b in range(count):
        n = runs // count + (1 if b < runs % count else 0)
        blocks.append((seed, n))
        seed += n
    return blocks


def _check_request(request):
    if not isinstance(request, dict) or request.get("op") not in ("run", "stop"):
        raise ValueError("not a request")
    if request["op"] == "run":
        a, first, runs = request.get("arguments"), request.get("first"), request.get("runs")
        if not (isinstance(a, list) and all(isinstance(x, str) for x in a) and isinstance(first, int)
                and isinstance(runs, int) and first >= 0 and runs >= 1):
            raise ValueError("malformed run request")
    return request


def _answer(client, data, sha256, request, token):
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    futures = [client.submit(run_block, data, sha256, request["arguments"], first, n,
                             key="pcdgen-tune-%s-%d" % (token, i), pure=False)
               for i, (first, n) in enumerate(_blocks(request["first"], request["runs"], workers))]
    try:
        results = client.gather(futures)
    finally:
        client.cancel(futures)
    for r in results:
        if "error" in r:
            return {"error": r["error"]}
    return {"blocks": [r["json"] for r in results]}


def _serve(path, client, data, sha256):
    saved = os.umask(0o077)
    try:
        server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        server.bind(path)
    finally:
        os.umask(saved)
    server.listen(4)
    token, count = uuid.uuid4().hex[:12], 0
    with server:
        while True:
            connection, _ = server.accept()
            with connection:
                text = b""
                while True:
                    chunk = connection.recv(1 << 16)
                    if not chunk:
                        break
                    text += chunk
                if not text:  # pcdgen's probe that the socket listens
                    continue
                try:
                    request = _check_request(json.loads(text.decode("utf-8")))
                except (ValueError, UnicodeDecodeError) as e:
                    connection.sendall((json.dumps({"error": "bad request: %s" % e}) + "\n").encode())
                    continue
                if request["op"] == "stop":
                    connection.sendall(b'{"stopped": true}\n')
                    return
                count += 1
                try:
                    reply = _answer(client, data, sha256, request, "%s-%d" % (token, count))
                except Exception as e:  # a worker lost, a task that raised: one line for pcdgen
                    reply = {"error": _study_cluster._one_line(e)}
                connection.sendall((json.dumps(reply) + "\n").encode())


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m pcdgen._tune_dask", description=__doc__.split("\n\n")[0])
    p.add_argument("--socket", required=True)
    p.add_argument("--simulator", required=True)
    p.add_argument("--sha256", required=True)
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--workers", type=int)
    g.add_argument("--scheduler")
    a = p.parse_args(argv)
    with open(a.simulator, "rb") as f:
        data = f.read()
    if hashlib.sha256(data).hexdigest() != a.sha256:
        # pcdgen puts its own "pcdgen tune: error:" before what this process says.
        print("the simulator copy does not have its hash", file=sys.stderr)
        return 1
    try:
        with _study_cluster.client(a.workers, a.scheduler) as client:
            [shared] = client.scatter([data], broadcast=True, hash=False)
            _serve(a.socket, client, shared, a.sha256)
    except _study_cluster.ClusterError as e:
        print(e, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
