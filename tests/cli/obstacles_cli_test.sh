#!/usr/bin/env bash
# The obstacle scenarios of docs/obstacles.md through the real command line: every logged sample
# of both controllers clear of every obstacle (the CSV's clearance columns, and the same distances
# recomputed here from the logged x, y), the summary's least clearance, and the report's claim
# and saddles.
set -euo pipefail
source "$(dirname "$0")/common.sh"
export PCDGEN_CACHE_DIR="$work/cache"
spec="$top/systems/vertical_coin_obstacles.yaml"

"$pcdgen" analyze "$spec" --no-design --json "$work/report.json" > "$work/report.md"
grep -q "^## Obstacles" "$work/report.md" || fail "no Obstacles section in the Markdown report"
python3 - "$work/report.json" <<'PY' || fail "report: obstacles section"
import json, sys
o = json.load(open(sys.argv[1]))["obstacles"]
assert o["nonnegative"]["status"] == "proved", o["nonnegative"]
cp = o["critical_points"]
assert cp["searched"] and cp["converged"] > 0
kinds = [p["kind"] for p in cp["points"]]
assert kinds.count("minimum") == 1, kinds
assert cp["saddles"] >= 1, kinds            # a disc between start and goal has a saddle behind it
for p in cp["points"]:
    assert min(p["clearance"].values()) > 0, p
    if p["kind"] == "minimum":
        assert abs(p["s"]["x"]) < 1e-8 and abs(p["s"]["y"]) < 1e-8 and p["phi_s"] < 1e-12, p
PY

for controller in pbvc pbsc; do
  "$pcdgen" simulate "$spec" --controller "$controller" --out "$work/out" --no-plot -q > "$work/$controller.txt"
  grep -q "converged = yes" "$work/$controller.txt" || fail "$controller did not converge: $(cat "$work/$controller.txt")"
  grep -q "^clearance: least " "$work/$controller.txt" || fail "no clearance line: $(cat "$work/$controller.txt")"
  python3 - "$work/out/vertical_coin_obstacles-$controller.csv" "$work/out/vertical_coin_obstacles-$controller.json" <<'PY' || fail "$controller clearance"
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
summary = json.load(open(sys.argv[2]))
discs = [((1.35, -0.85), 0.2), ((0.55, -0.25), 0.1)]   # systems/vertical_coin_obstacles.yaml
radius = 0.3
least = math.inf
for row in rows:
    x, y = float(row["x"]), float(row["y"])
    for k, ((cx, cy), r) in enumerate(discs):
        d = math.hypot(x - cx, y - cy) - r - radius
        assert d > 0, (row["t"], k, d)
        assert abs(float(row["clearance_disc%d" % (k + 1)]) - d) < 1e-12, (row["t"], k)
        least = min(least, d)
c = summary["clearance"]
assert c["positive"] is True and c["samples"] == len(rows), c
assert abs(c["least"] - least) < 1e-12, (c["least"], least)
PY
done
