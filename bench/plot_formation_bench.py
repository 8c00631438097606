#!/usr/bin/env python3
"""Cost per robot against the number of robots, from bench/formation_bench.cpp's JSON.

usage: bench/plot_formation_bench.py BENCH_JSON OUT_PNG

BENCH_JSON is Google Benchmark's --benchmark_out (format json), with or without repetitions
(medians are used when present). Writes OUT_PNG with gnuplot (log-scale N), and prints the table
of ns per robot and the ratios against the hand-written closed form of the same run.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

SERIES = [("BM_HandWritten", "hand-written closed form"),
          ("BM_GeneratedReduced", "generated reduced dynamics"),
          ("BM_ClosedLoopSample", "PBSC control step + one RK4 step")]


def per_robot(path):
    with open(path) as f:
        runs = json.load(f)["benchmarks"]
    have_medians = any(r.get("aggregate_name") == "median" for r in runs)
    out = {}
    for r in runs:
        if have_medians and r.get("aggregate_name") != "median":
            continue
        m = re.match(r"(BM_\w+)<(\d+)>", r["name"])
        if not m or "error_occurred" in r:
            continue
        robots = int(m.group(2))
        ns = r["cpu_time"] * {"ns": 1, "us": 1e3, "ms": 1e6}[r["time_unit"]]
        out.setdefault(m.group(1), {})[robots] = ns / robots
    return out


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    data = per_robot(sys.argv[1])
    sizes = sorted(data.get("BM_HandWritten", {}))
    if not sizes:
        print("plot_formation_bench: no BM_HandWritten results in " + sys.argv[1], file=sys.stderr)
        return 1
    print("| N | hand-written | generated | ratio | closed-loop sample | ratio |")
    print("|---|---|---|---|---|---|")
    for n in sizes:
        h = data["BM_HandWritten"][n]
        g = data.get("BM_GeneratedReduced", {}).get(n, float("nan"))
        c = data.get("BM_ClosedLoopSample", {}).get(n, float("nan"))
        print(f"| {n} | {h:.1f} ns | {g:.1f} ns | {g / h:.2f}x | {c:.0f} ns | {c / h:.1f}x |")
    with tempfile.TemporaryDirectory() as work:
        plots = []
        for key, title in SERIES:
            if key not in data:
                continue
            dat = os.path.join(work, key + ".dat")
            with open(dat, "w") as f:
                for n in sorted(data[key]):
                    f.write(f"{n} {data[key][n]}\n")
            plots.append(f"'{dat}' using 1:2 with linespoints lw 2 title '{title}'")
        script = "\n".join([
            "set terminal pngcairo size 900,560 font 'sans,11' noenhanced",
            "set output '" + sys.argv[2].replace("'", "") + "'",
            "set logscale xy",
            "set xlabel 'robots N'",
            "set ylabel 'CPU time per robot [ns]'",
            "set title 'Ring formation of N robots: cost per robot (bench/formation_bench.cpp)'",
            "set key center right",  # between the sample (above) and the dynamics (below)
            "set grid",
            "set xtics (4, 16, 64, 256)",
            "set xrange [3:340]",
            "plot " + ", ".join(plots),
        ])
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
