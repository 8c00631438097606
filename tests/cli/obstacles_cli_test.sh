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

# With the design: the saddle behind the larger post lies in the separation problem's band, so the
# band's separation is 0 (every G_σ passes through a point where ∇ϕs = 0). Checked here against the
# closed form of ϕs: the reported point is critical, and its ϕs is the reported one, inside the band.
"$pcdgen" analyze "$spec" --json "$work/design.json" > "$work/design.md"
grep -q "^\*\*(28) fails on the start's level set.\*\*" "$work/design.md" || fail "no (28) verdict in the design report"
python3 - "$work/design.json" <<'PY' || fail "separation through the saddle"
import json, math, sys
sep = json.load(open(sys.argv[1]))["controllability"]["design"]["separation"]
discs = [((1.35, -0.85), 0.2), ((0.55, -0.25), 0.1)]   # systems/vertical_coin_obstacles.yaml, ks = 10, k_o = 0.2
def phi(x, y, p):
    factor = 1 + 0.2 * sum(2 * (r + 0.3) / ((x - cx) ** 2 + (y - cy) ** 2 - (r + 0.3) ** 2) for (cx, cy), r in discs)
    return 5 * (x * x + y * y + p * p) * factor
for which in ("spec", "design"):
    s = sep[which]
    m = s["meets_at_critical_point"]
    assert m is not None, (which, s)
    x, y, p = m["s"]["x"], m["s"]["y"], m["s"]["phi"]
    h = 1e-6
    grad = [(phi(x + h, y, p) - phi(x - h, y, p)) / (2 * h), (phi(x, y + h, p) - phi(x, y - h, p)) / (2 * h),
            (phi(x, y, p + h) - phi(x, y, p - h)) / (2 * h)]
    assert max(abs(g) for g in grad) < 1e-5 * max(1.0, phi(x, y, p)), (which, grad)
    assert abs(phi(x, y, p) - m["phi_s"]) < 1e-9 * m["phi_s"], (phi(x, y, p), m)
    assert s["delta_o"] <= m["phi_s"] <= s["phi_max"], s
    assert abs(s["phi_max"] - phi(2.5, -1.5, 0.5)) < 1e-9 * s["phi_max"], s   # the band's top: ϕs(s0)
PY
# A start below the saddle's level (ϕs(s0) ≈ 1.3 < 43.7): no critical point in the band, no verdict.
sed -E 's/q0: \{[^}]*\}/q0: {x: 0.4, y: 0.3, phi: 0.2, theta: 0}/' "$spec" > "$work/near.yaml"
"$pcdgen" analyze "$work/near.yaml" --json "$work/near.json" > "$work/near.md"
grep -q "(28) fails" "$work/near.md" && fail "a (28) verdict below the saddle's level"
python3 - "$work/near.json" <<'PY' || fail "separation below the saddle"
import json, sys
sep = json.load(open(sys.argv[1]))["controllability"]["design"]["separation"]
for which in ("spec", "design"):
    assert sep[which]["evaluated"] and sep[which]["meets_at_critical_point"] is None, sep[which]
    assert sep[which]["phi_max"] < 43, sep[which]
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

# PBSC's obstacle rule (docs/obstacles.md): every switch it took had a clear path to its manifold,
# its counts are consistent, and a run in which it refused nothing is the run before the rule:
# t_stop 58.23 s (docs/obstacles.md's table, measured before the rule existed).
grep -q "^PBSC obstacle rule: " "$work/pbsc.txt" || fail "no obstacle rule line: $(cat "$work/pbsc.txt")"
python3 - "$work/out/vertical_coin_obstacles-pbsc.json" <<'PY' || fail "pbsc obstacle rule"
import json, sys
s = json.load(open(sys.argv[1]))
taken = [e for e in s["switches"] if e["to"] != 0]
assert taken, s["switches"]
# A switch is clear exactly when its path's clearance is positive; the others are the fallbacks.
assert all(e["clear"] == (e["path_clearance"] is not None and e["path_clearance"] > 0) for e in taken), taken
refused, fallbacks = s["switch_refused_candidates"], s["switch_fallbacks"]
assert fallbacks == sum(1 for e in taken if not e["clear"]), (fallbacks, taken)
assert refused == sum(e["refused"] for e in taken) and refused >= fallbacks, (refused, taken)
if refused == 0:
    assert abs(s["t_stop"] - 58.23) < 0.005, s["t_stop"]
print("pbsc: %d switches, %d manifolds passed over, %d fallbacks, t_stop %.3f s" % (len(taken), refused, fallbacks, s["t_stop"]))
PY

# --monte-carlo: a box wide enough that some draws land in the larger post (inflated radius 0.5 m),
# which must be drawn again (run 8 of this seed stream is); every run's start recomputed clear here, every run clear throughout,
# and one run repeated alone from its q0 gives the same least clearance from its CSV.
"$pcdgen" simulate "$spec" --controller pbvc --monte-carlo 8 --mc-box-s 1.2 --t-final 15 --out "$work/mc" -q \
  > "$work/mc.txt"
grep -q "^clearance: least .* over all runs; 0 run(s) touched" "$work/mc.txt" || fail "Monte Carlo: $(cat "$work/mc.txt")"
python3 - "$work/mc/vertical_coin_obstacles-pbvc-montecarlo.json" "$spec" "$work/repeat.yaml" <<'PY' || fail "Monte Carlo clearance"
import json, math, re, sys
study = json.load(open(sys.argv[1]))
discs = [((1.35, -0.85), 0.2), ((0.55, -0.25), 0.1)]   # systems/vertical_coin_obstacles.yaml
radius = 0.3
def clearance(x, y):
    return min(math.hypot(x - cx, y - cy) - r - radius for (cx, cy), r in discs)
assert study["success_rule"]["clearance_positive"] is True
redrawn = 0
for run in study["runs"]:
    x, y = run["q0"][0], run["q0"][1]
    assert abs(x - 2.5) <= 1.2 and abs(y + 1.5) <= 1.2, run["q0"]
    assert clearance(x, y) > 0, run                       # the start drawn is clear
    c = run["clearance"]
    assert c["least"] > 0 and c["least"] <= clearance(x, y) + 1e-12, run
    redrawn += c["start_draws"] > 1
assert redrawn >= 1 and study["clearance"]["starts_redrawn"] == redrawn, study["clearance"]
assert study["clearance"]["runs_not_clear"] == 0
assert study["clearance"]["least"] == min(r["clearance"]["least"] for r in study["runs"])
# Repeat the first redrawn run alone: the spec with its q0.
run = next(r for r in study["runs"] if r["clearance"]["start_draws"] > 1)
text = open(sys.argv[2]).read()
q0 = "{x: %r, y: %r, phi: %r, theta: %r}" % tuple(run["q0"])
text, n = re.subn(r"q0: \{[^}]*\}", "q0: " + q0, text)
assert n == 1
open(sys.argv[3], "w").write(text)
print(run["clearance"]["least"])
PY
"$pcdgen" simulate "$work/repeat.yaml" --controller pbvc --t-final 15 --out "$work/repeat" --no-plot -q > /dev/null
least=$(python3 - "$work/mc/vertical_coin_obstacles-pbvc-montecarlo.json" <<'PY'
import json, sys
print(next(r for r in json.load(open(sys.argv[1]))["runs"] if r["clearance"]["start_draws"] > 1)["clearance"]["least"])
PY
)
python3 - "$work/repeat/vertical_coin_obstacles-pbvc.json" "$least" <<'PY' || fail "Monte Carlo run repeated alone"
import json, sys
alone = json.load(open(sys.argv[1]))["clearance"]["least"]
assert abs(alone - float(sys.argv[2])) < 1e-9, (alone, sys.argv[2])
PY
