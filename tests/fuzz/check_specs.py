#!/usr/bin/env python3
"""Runs `pcdgen analyze` on hostile specs and checks the bad-input contract on each:

  - exit status 0 or 1, never a signal, a sanitizer report (non-zero other status) or exit 3;
  - exit 1: the first line of stderr is `SPEC:LINE[:COL]: error: MESSAGE` naming the spec file,
    and no file at all is left in the output directory (neither report, nor a temporary);
  - exit 0: both reports are written and the JSON parses;
  - done within the time limit (the process group is killed past it, Singular included).

The specs are either the deterministic mutants of tests/fuzz/mutants.py (--mutants SOURCES...,
optionally one shard of them) or spec files given with --specs. Prints one line per failure and
a closing 'N passed, N failed' line; exit status 1 when anything failed.
"""
import argparse
import json
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mutants  # noqa: E402


def limit_memory(megabytes):
    def apply():
        os.setsid()
        if megabytes > 0:
            resource.setrlimit(resource.RLIMIT_AS, (megabytes << 20, megabytes << 20))
    return apply


def check(pcdgen, spec, work, timeout, memory_mb, log=None):
    """'' when the spec met the contract, else what went wrong. `log` gets (exit, seconds, first line)."""
    out = os.path.join(work, "out")
    os.mkdir(out)
    json_path, md_path = os.path.join(out, "x.json"), os.path.join(out, "x.md")
    command = [pcdgen, "analyze", spec, "--json", json_path, "--markdown", md_path, "--no-design"]
    start = time.monotonic()
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                            preexec_fn=limit_memory(memory_mb))
    try:
        _, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return f"still running after {timeout:g} s (killed)"
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # whatever it left behind (Singular)
        except ProcessLookupError:
            pass
    seconds = time.monotonic() - start
    err = err.decode("utf-8", "replace")
    first = err.split("\n", 1)[0]
    left = sorted(os.listdir(out))
    if log:
        log(proc.returncode, seconds, first)
    if proc.returncode < 0:
        return f"killed by signal {-proc.returncode} after {seconds:.1f} s: {first[:300]}"
    if proc.returncode == 1:
        located = re.match(re.escape(spec) + r":[1-9]\d*(:[1-9]\d*)?: error: \S", first)
        if not located:
            return f"exit 1 without a located first line: {first[:300]!r}"
        if left:
            return f"exit 1 but left {left} behind"
        return ""
    if proc.returncode == 0:
        if left != ["x.json", "x.md"]:
            return f"exit 0 but the output directory holds {left}"
        try:
            with open(json_path, encoding="utf-8") as f:
                json.load(f)
        except (ValueError, UnicodeDecodeError) as e:
            return f"exit 0 but the JSON report does not parse: {e}"
        return ""
    return f"exit {proc.returncode} after {seconds:.1f} s: {first[:300]!r}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--pcdgen", required=True)
    parser.add_argument("--timeout", type=float, default=10.0, help="seconds per spec")
    parser.add_argument("--memory-mb", type=int, default=4096,
                        help="address-space limit per run (0: none, as sanitizers need)")
    parser.add_argument("--shard", default="0/1", help="I/N: every N-th mutant from the I-th")
    parser.add_argument("--seed", default="pcdgen-mutants-1")
    parser.add_argument("--per-source", type=int, default=110)
    parser.add_argument("--keep", help="directory to copy failing specs into")
    parser.add_argument("-v", "--verbose", action="store_true", help="print every spec's exit, time and error")
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--mutants", nargs="+", metavar="SOURCE", help="mutate these specs (or directories' *.yaml)")
    group.add_argument("--specs", nargs="+", metavar="SPEC", help="check these specs (or directories' *.yaml) as they are")
    args = parser.parse_args()
    shard, shards = (int(x) for x in args.shard.split("/"))

    passed, failed = 0, 0
    with tempfile.TemporaryDirectory(prefix="pcdgen_mutants_") as tmp:
        if args.mutants:
            cases = mutants.corpus(args.seed, mutants.spec_files(args.mutants), args.per_source)[shard::shards]
            specs = []
            for name, data, tags in cases:
                path = os.path.join(tmp, name + ".yaml")
                with open(path, "wb") as f:
                    f.write(data)
                specs.append((path, f"{name} [{tags}]"))
        else:
            specs = [(os.path.abspath(s), os.path.relpath(s)) for s in mutants.spec_files(args.specs)]
        for k, (spec, label) in enumerate(specs):
            work = os.path.join(tmp, f"run{k}")
            os.mkdir(work)
            log = (lambda code, sec, first, label=label: print(f"{label}: exit {code} {sec:.2f} s {first[:160]}")) \
                if args.verbose else None
            problem = check(args.pcdgen, spec, work, args.timeout, args.memory_mb, log)
            shutil.rmtree(work)
            if problem:
                failed += 1
                print(f"FAIL {label}: {problem}", flush=True)
                if args.keep:
                    os.makedirs(args.keep, exist_ok=True)
                    shutil.copy(spec, args.keep)
            else:
                passed += 1
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
