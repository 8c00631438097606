#!/usr/bin/env bash
# The clearance of a `--plant mujoco` run: the coin around its two posts, driven by the generated
# PBVC through MuJoCo's contacts (the posts are not in the MJCF: they constrain ϕs only). The CSV's
# clearance columns and the summary's least clearance are the spec's obstacles against MuJoCo's
# logged x, y, recomputed here; the run keeps clear of both posts on every sample.
set -euo pipefail
source "$(dirname "$0")/../cli/common.sh"
export PCDGEN_CACHE_DIR="$work/cache"

# systems/vertical_coin_obstacles.yaml with vertical_coin.yaml's plant block (the same coin).
mkdir -p "$work/robot/mjcf"
cp "$top/systems/mjcf/vertical_coin.xml" "$work/robot/mjcf/"
spec="$work/robot/vertical_coin_obstacles.yaml"
{
  cat "$top/systems/vertical_coin_obstacles.yaml"
  sed -n '/^plant:/,/^$/p' "$top/systems/vertical_coin.yaml"
} > "$spec"
grep -q "^  mjcf: mjcf/vertical_coin.xml" "$spec" || fail "the plant block was not copied"

"$pcdgen" simulate "$spec" --plant mujoco --controller pbvc --t-final 20 --out "$work/out" --no-plot -q \
  > "$work/run.txt" 2> "$work/run.err" || fail "mujoco run failed: $(cat "$work/run.err")"
grep -q "converged = yes" "$work/run.txt" || fail "PBVC around the posts did not converge on MuJoCo: $(cat "$work/run.txt")"
grep -q "^clearance: least " "$work/run.txt" || fail "no clearance line: $(cat "$work/run.txt")"
python3 - "$work/out/vertical_coin_obstacles-pbvc-mujoco.csv" "$work/out/vertical_coin_obstacles-pbvc-mujoco.json" <<'PY' \
  || fail "MuJoCo clearance"
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
summary = json.load(open(sys.argv[2]))
assert summary["plant"]["kind"] == "mujoco", summary["plant"]
discs = [((1.35, -0.85), 0.2), ((0.55, -0.25), 0.1)]   # systems/vertical_coin_obstacles.yaml
radius = 0.3
least, when = math.inf, None
for row in rows:
    x, y = float(row["x"]), float(row["y"])
    for k, ((cx, cy), r) in enumerate(discs):
        d = math.hypot(x - cx, y - cy) - r - radius
        assert d > 0, (row["t"], k, d)
        assert abs(float(row["clearance_disc%d" % (k + 1)]) - d) < 1e-12, (row["t"], k)
        if d < least:
            least, when = d, float(row["t"])
c = summary["clearance"]
assert c["positive"] is True and c["samples"] == len(rows), c
assert abs(c["least"] - least) < 1e-12, (c["least"], least)
# The plant is MuJoCo's, not the ideal one: the path is not the committed ideal run's exactly,
# but it starts where the spec says and ends near the goal.
assert abs(float(rows[0]["x"]) - 2.5) < 1e-9 and abs(float(rows[0]["y"]) + 1.5) < 1e-9
assert math.hypot(float(rows[-1]["x"]), float(rows[-1]["y"])) < 0.05, rows[-1]
print("least clearance %.4f m at t = %.3f s over %d samples" % (least, when, len(rows)))
PY
