#!/usr/bin/env python3
"""The evidence of docs/obstacles.md: each scenario with both controllers from the spec's initial
state, and a Monte Carlo over initial states drawn in the free space, through the Python package
(pcdgen.compile, docs/python.md). The clearance is computed here from the logged configurations,
independently of the command line's columns (sim/clearance.cpp). Writes docs/obstacles/*.png
(gnuplot) and docs/obstacles/study.json, and prints the tables of docs/obstacles.md.

Usage: PYTHONPATH=generator/python PCDGEN=$PWD/build/pcdgen python3 scripts/obstacles_study.py \
           [--runs N] [--seed S] SPEC...
"""

import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile

import numpy as np

import pcdgen

TOP = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def polygon_distance(vertices, p):
    """Signed Euclidean distance from p to a convex polygon (negative inside)."""
    m = len(vertices)
    area = sum(vertices[i][0] * vertices[(i + 1) % m][1] - vertices[(i + 1) % m][0] * vertices[i][1] for i in range(m))
    sign = 1.0 if area > 0 else -1.0
    inside, nearest, deepest = True, math.inf, -math.inf
    for i in range(m):
        a, b = vertices[i], vertices[(i + 1) % m]
        ex, ey = b[0] - a[0], b[1] - a[1]
        length = math.hypot(ex, ey)
        h = sign * (ey * (p[0] - a[0]) - ex * (p[1] - a[1])) / length
        inside &= h <= 0
        deepest = max(deepest, h)
        t = min(1.0, max(0.0, ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / length**2))
        nearest = min(nearest, math.hypot(p[0] - a[0] - t * ex, p[1] - a[1] - t * ey))
    return deepest if inside else nearest


class Scene:
    def __init__(self, report, coordinate_names):
        o = report["obstacles"]
        self.o = o
        self.radius = o["robot_radius"]
        self.separation = o["separation"]
        px, py = o["position"]
        if px in coordinate_names:
            self.robots = [(coordinate_names.index(px), coordinate_names.index(py))]
        else:
            self.robots, k = [], 1
            while px + str(k) in coordinate_names:
                self.robots.append((coordinate_names.index(px + str(k)), coordinate_names.index(py + str(k))))
                k += 1
        self.box = o["workspace"]

    def clearance(self, q):
        """Per row of q: the least clearance to the obstacles and (formations) between robots."""
        obstacle = np.full(len(q), math.inf)
        for ob in self.o["obstacles"]:
            for i, j in self.robots:
                if ob["kind"] == "disc":
                    d = np.hypot(q[:, i] - ob["center"][0], q[:, j] - ob["center"][1]) - ob["radius"]
                else:
                    d = np.array([polygon_distance(ob["vertices"], (a, b)) for a, b in zip(q[:, i], q[:, j])])
                obstacle = np.minimum(obstacle, d - self.radius)
        robots = np.full(len(q), math.inf)
        for a in range(len(self.robots)):
            for b in range(a + 1, len(self.robots)):
                (i, j), (k, m) = self.robots[a], self.robots[b]
                robots = np.minimum(robots, np.hypot(q[:, i] - q[:, k], q[:, j] - q[:, m]) - self.separation)
        return obstacle, robots

    def draw(self, q0, rng, margin):
        """A configuration with every robot in the workspace, `margin` clear of the obstacles and of each other."""
        while True:
            q = np.array(q0, dtype=float)
            for i, j in self.robots:
                q[i] = rng.uniform(*self.box[0])
                q[j] = rng.uniform(*self.box[1])
            o, r = self.clearance(q[None, :])
            if o[0] > margin and (len(self.robots) < 2 or r[0] > margin):
                return q


def gnuplot(script):
    subprocess.run(["gnuplot"], input=script, text=True, check=True)


def without_obstacles(spec, out):
    """The spec's text with its control.obstacles block removed: the same robot, goal and start."""
    lines, kept, skipping = open(spec).read().splitlines(), [], False
    for line in lines:
        indent = len(line) - len(line.lstrip())
        if line.strip() == "obstacles:":
            skipping, depth = True, indent
            continue
        if skipping and (not line.strip() or indent > depth or line.lstrip().startswith("#")):
            continue
        skipping = False
        kept.append(line)
    path = os.path.join(out, "baseline-" + os.path.basename(spec))
    with open(path, "w") as f:
        f.write("\n".join(kept) + "\n")
    return path


def study(spec, runs, seed, out, figures):
    report = pcdgen.analyse(spec, design=False)
    system = pcdgen.compile(spec)
    names = list(system.coordinate_names)
    scene = Scene(report, names)
    name = os.path.splitext(os.path.basename(spec))[0]
    saddles = [p for p in report["obstacles"]["critical_points"]["points"] if p["index"] > 0]
    result = {"system": name, "critical_points": report["obstacles"]["critical_points"], "runs": {}, "baseline": {}}
    baseline = pcdgen.compile(without_obstacles(spec, out))
    rng = random.Random(seed)
    starts = []
    for _ in range(runs):
        q = scene.draw(system.default_q0, rng, 0.05)
        for k in range(len(names)):
            if names[k].startswith("theta"):
                q[k] = rng.uniform(-math.pi, math.pi)
        starts.append(q)
    for controller in ("pbvc", "pbsc"):
        run = system.simulate(controller=controller)
        o, r = scene.clearance(run["q"])
        t = run["t"]
        with open(os.path.join(out, f"{name}-{controller}.dat"), "w") as f:
            for k in range(len(t)):
                row = [t[k]] + [run["q"][k, c] for pair in scene.robots for c in pair] + [o[k], r[k] if math.isfinite(r[k]) else 0]
                f.write(" ".join(f"{v:.6g}" for v in row) + "\n")
        entry = {
            "converged": bool(run["summary"]["converged"]),
            "t_stop": run["summary"]["t_stop"],
            "least_clearance_obstacles": float(o.min()) if math.isfinite(o.min()) else None,
            "least_clearance_robots": float(r.min()) if math.isfinite(r.min()) else None,
            "peak_inputs": {i["name"]: i["peak_u_cmd"] for i in run["summary"]["inputs"]},
            "limited_fraction": {i["name"]: i["limited_fraction"] for i in run["summary"]["inputs"]},
            "samples": len(t),
        }
        # The same start without the barrier factor: how close the spec's ϕ₀ alone comes.
        b = baseline.simulate(controller=controller)
        bo, br = scene.clearance(b["q"])
        result["baseline"][controller] = {"converged": bool(b["summary"]["converged"]), "t_stop": b["summary"]["t_stop"],
                                          "least_clearance_obstacles": float(bo.min()),
                                          "samples_inside": int((bo <= 0).sum()), "samples": len(bo)}
        with open(os.path.join(out, f"{name}-{controller}-baseline.dat"), "w") as f:
            for k in range(len(b["t"])):
                f.write(" ".join(f"{b['q'][k, c]:.6g}" for pair in scene.robots for c in pair) + "\n")
        mc = []
        for q0 in starts:
            m = system.simulate(controller=controller, q0=list(q0))
            mo, mr = scene.clearance(m["q"])
            final = m["q"][-1]
            stall = None
            if not m["summary"]["converged"]:
                for p in saddles:
                    if all(abs(final[names.index(k)] - v) < 0.05 for k, v in p["s"].items()):
                        stall = p["s"]
            mc.append({"q0": [float(v) for v in q0], "converged": bool(m["summary"]["converged"]),
                       "t_stop": m["summary"]["t_stop"], "least_clearance": float(min(mo.min(), mr.min())),
                       "stalled_at_saddle": stall, "status": m["summary"]["status"]})
        entry["monte_carlo"] = {
            "runs": len(mc),
            "converged_fraction": sum(x["converged"] for x in mc) / max(1, len(mc)),
            "least_clearance": min(x["least_clearance"] for x in mc) if mc else None,
            "all_clear": all(x["least_clearance"] > 0 for x in mc),
            "stalled_at_saddle": sum(x["stalled_at_saddle"] is not None for x in mc),
            "t_stop_median": float(np.median([x["t_stop"] for x in mc if x["t_stop"] is not None]))
            if any(x["t_stop"] is not None for x in mc) else None,
            "runs_detail": mc,
        }
        result["runs"][controller] = entry
    # Figures: the paths with the (inflated) obstacles, and the clearance over time.
    objects = []
    n = 1
    for ob in report["obstacles"]["obstacles"]:
        if ob["kind"] == "disc":
            c, rr = ob["center"], ob["radius"]
            objects.append(f"set object {n} circle at {c[0]},{c[1]} size {rr} fc rgb '#888888' fs solid 0.6 noborder")
            objects.append(f"set object {n + 1} circle at {c[0]},{c[1]} size {rr + scene.radius} fc rgb '#888888' fs empty border lc rgb '#888888' dt 2")
            n += 2
        else:
            pts = " to ".join(f"{v[0]},{v[1]}" for v in ob["vertices"] + [ob["vertices"][0]])
            objects.append(f"set object {n} polygon from {pts} fc rgb '#888888' fs solid 0.6 noborder")
            n += 1
    columns = 2 * len(scene.robots)
    plots = []
    for controller, colour in (("pbvc", "#1f77b4"), ("pbsc", "#d62728")):
        dat = os.path.join(out, f"{name}-{controller}.dat")
        for k in range(len(scene.robots)):
            title = f"'{controller.upper()}'" if k == 0 else "notitle"
            plots.append(f"'{dat}' using {2 + 2 * k}:{3 + 2 * k} with lines lc rgb '{colour}' lw 1.5 " + (f"title {title}" if k == 0 else "notitle"))
    for controller, colour in (("pbvc", "#1f77b4"), ("pbsc", "#d62728")):
        dat = os.path.join(out, f"{name}-{controller}-baseline.dat")
        for k in range(len(scene.robots)):
            plots.append(f"'{dat}' using {1 + 2 * k}:{2 + 2 * k} with lines dt 3 lc rgb '{colour}' lw 1 " +
                         (f"title '{controller.upper()} without obstacles in ϕs'" if k == 0 else "notitle"))
    for p in saddles:
        i, j = scene.robots[0]
        plots.append(f"'+' using ({p['s'][names[i]]}):({p['s'][names[j]]}) every ::0::0 with points pt 2 ps 2 lc rgb 'black' notitle")
    gnuplot("\n".join([
        "set terminal pngcairo size 800,700 font ',11' noenhanced",
        f"set output '{os.path.join(figures, name + '-paths.png')}'",
        "set size ratio -1", "set key top right", f"set xrange [{scene.box[0][0]}:{scene.box[0][1]}]",
        f"set yrange [{scene.box[1][0]}:{scene.box[1][1]}]", "set xlabel 'x [m]'", "set ylabel 'y [m]'",
        f"set title '{name}: paths (grey: obstacles, dashed: inflated by the robot radius, x: saddles)'",
        *objects, "plot " + ", ".join(plots)]) + "\n")
    clear = [f"'{os.path.join(out, name + '-' + c + '.dat')}' using 1:{2 + columns} with lines lc rgb '{col}' title '{c.upper()}: obstacles'"
             for c, col in (("pbvc", "#1f77b4"), ("pbsc", "#d62728"))]
    if len(scene.robots) > 1:
        clear += [f"'{os.path.join(out, name + '-' + c + '.dat')}' using 1:{3 + columns} with lines dt 2 lc rgb '{col}' title '{c.upper()}: robots'"
                  for c, col in (("pbvc", "#1f77b4"), ("pbsc", "#d62728"))]
    gnuplot("\n".join([
        "set terminal pngcairo size 800,400 font ',11' noenhanced",
        f"set output '{os.path.join(figures, name + '-clearance.png')}'",
        "set xlabel 't [s]'", "set ylabel 'least clearance [m]'", "set yrange [0:*]", "set key top right",
        f"set title '{name}: least clearance over time'", "plot " + ", ".join(clear)]) + "\n")
    return result


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("specs", nargs="+")
    parser.add_argument("--runs", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--figures", default=os.path.join(TOP, "docs", "obstacles"))
    args = parser.parse_args()
    os.makedirs(args.figures, exist_ok=True)
    results = []
    with tempfile.TemporaryDirectory() as out:
        for spec in args.specs:
            results.append(study(spec, args.runs, args.seed, out, args.figures))
    for r in results:
        for c, e in r["runs"].items():
            mc = e["monte_carlo"]
            print(f"| {r['system']} | {c.upper()} | {'yes' if e['converged'] else 'no'} | {e['t_stop']} | "
                  f"{e['least_clearance_obstacles']} | {e['least_clearance_robots']} | "
                  f"{', '.join(f'{k} {v:.3g}' for k, v in e['peak_inputs'].items())} | "
                  f"{mc['runs']} | {100 * mc['converged_fraction']:.0f} % | {mc['least_clearance']:.4g} | {mc['stalled_at_saddle']} | {mc['t_stop_median']} |")
            b = r["baseline"][c]
            print(f"  baseline without obstacles in phi_s: least clearance {b['least_clearance_obstacles']:.4g} m, "
                  f"{b['samples_inside']} of {b['samples']} samples inside, converged {b['converged']}, t_stop {b['t_stop']}")
    with open(os.path.join(args.figures, "study.json"), "w") as f:
        json.dump(results, f, indent=1)
    sys.exit(0 if all(e["least_clearance_obstacles"] is None or e["least_clearance_obstacles"] > 0 for r in results for e in r["runs"].values()) else 1)


if __name__ == "__main__":
    main()
