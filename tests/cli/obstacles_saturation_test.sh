#!/usr/bin/env bash
# Contacts under saturation (docs/obstacles.md): the coin with two posts and its quadratic ϕ₀, from
# starts far out (x, y, φ within 1 m of q0, θ within ±3.14), touches a post in some PBSC runs, and
# every such run reports its approach: the first contact's time and how many samples of the approach
# had an input at its limit. Both are recomputed here from the run's CSV (clearance from the logged
# x, y and the spec's discs; clipping from the command and applied columns). With the bounded pull of
# systems/obstacles/vertical_coin_obstacles_bounded.yaml the same kind of study keeps every run clear.
set -euo pipefail
source "$(dirname "$0")/common.sh"
export PCDGEN_CACHE_DIR="$work/cache"
quadratic="$top/systems/vertical_coin_obstacles.yaml"
bounded="$top/systems/obstacles/vertical_coin_obstacles_bounded.yaml"
wide=(--controller pbsc --mc-box-s 1.0 --mc-box-r 3.14 --no-realism -q)

"$pcdgen" simulate "$quadratic" --monte-carlo 16 "${wide[@]}" --out "$work/q" > "$work/q.txt"
grep -q "run(s) touched an obstacle or a robot (.* with an input at its limit on the approach" "$work/q.txt" ||
  fail "no contact line: $(cat "$work/q.txt")"
python3 - "$work/q/vertical_coin_obstacles-pbsc-montecarlo.json" "$quadratic" "$work/touching.yaml" <<'PY' || fail "quadratic study"
import json, re, sys
study = json.load(open(sys.argv[1]))
touching = [r for r in study["runs"] if r["clearance"]["least"] <= 0]
assert touching, "no run of this seed stream touched: the scenario no longer shows the defect"
assert study["clearance"]["runs_not_clear"] == len(touching)
for r in study["runs"]:
    c = r["clearance"]
    assert (c["contact"] is not None) == (c["least"] <= 0), r
    if c["contact"]:
        assert 0 < c["contact"]["clipped_samples"] <= c["contact"]["approach_samples"], r
assert study["clearance"]["runs_not_clear_clipped_approach"] == sum(
    r["clearance"]["contact"]["clipped_samples"] > 0 for r in touching)
text, n = re.subn(r"q0: \{[^}]*\}", "q0: {x: %r, y: %r, phi: %r, theta: %r}" % tuple(touching[0]["q0"]),
                  open(sys.argv[2]).read())
assert n == 1
open(sys.argv[3], "w").write(text)
json.dump(touching[0]["clearance"]["contact"], open(sys.argv[3] + ".contact", "w"))
th = study["pbsc_thresholds"]
open(sys.argv[3] + ".thresholds", "w").write("--separation %r --delta-m %r --eps-v %r" % (th["separation"], th["delta_m"], th["eps_v"]))
PY

# The first touching run alone, from its CSV, with the study's switching thresholds (generation
# computes them for the spec's own q0, and this spec's q0 is the run's).
# shellcheck disable=SC2046
"$pcdgen" simulate "$work/touching.yaml" --controller pbsc $(cat "$work/touching.yaml.thresholds") --out "$work/alone" --no-plot -q > "$work/alone.txt"
grep -q "^first contact at t = " "$work/alone.txt" || fail "no contact line: $(cat "$work/alone.txt")"
python3 - "$work/alone/vertical_coin_obstacles-pbsc.csv" "$work/alone/vertical_coin_obstacles-pbsc.json" \
  "$work/touching.yaml.contact" <<'PY' || fail "contact recomputed from the CSV"
import csv, json, math, sys
discs = [((1.35, -0.85), 0.2), ((0.55, -0.25), 0.1)]   # systems/vertical_coin_obstacles.yaml
radius = 0.3
rows = list(csv.DictReader(open(sys.argv[1])))
previous, approach, clipped = math.inf, 0, 0
for row in rows:
    c = min(math.hypot(float(row["x"]) - cx, float(row["y"]) - cy) - r - radius for (cx, cy), r in discs)
    if c > previous:
        approach = clipped = 0
    previous = c
    approach += 1
    clipped += any(abs(float(row["u_cmd_" + u]) - float(row[u])) > 1e-6 for u in ("u_roll", "u_steer"))
    if c <= 0:
        break
else:
    raise AssertionError("the run alone never touched")
contact = json.load(open(sys.argv[2]))["clearance"]["contact"]
in_study = json.load(open(sys.argv[3]))
assert abs(contact["t"] - float(row["t"])) < 1e-9, (contact, row["t"])
assert (contact["approach_samples"], contact["clipped_samples"]) == (approach, clipped), (contact, approach, clipped)
assert contact == in_study, (contact, in_study)
assert clipped > 0
PY

# The bounded pull: 40 starts of the same box, long enough for every run to stop, none touches.
"$pcdgen" simulate "$bounded" --monte-carlo 40 "${wide[@]}" --t-final 160 --out "$work/b" > "$work/b.txt"
grep -q "^clearance: least .* over all runs; 0 run(s) touched" "$work/b.txt" || fail "bounded: $(cat "$work/b.txt")"
python3 - "$work/b/vertical_coin_obstacles_bounded-pbsc-montecarlo.json" "$bounded" "$work/closest.yaml" <<'PY' || fail "bounded study"
import json, math, re, sys
study = json.load(open(sys.argv[1]))
discs = [((1.35, -0.85), 0.2), ((0.55, -0.25), 0.1)]   # the same posts
start = lambda q: min(math.hypot(q[0] - cx, q[1] - cy) - r - 0.3 for (cx, cy), r in discs)
for r in study["runs"]:
    assert r["stopped"], r
    assert 0 < r["clearance"]["least"] <= start(r["q0"]) + 1e-12, r
# The run that came closest to a post after its start, repeated alone below.
run = min(study["runs"], key=lambda r: r["clearance"]["least"] - start(r["q0"]))
text, n = re.subn(r"q0: \{[^}]*\}", "q0: {x: %r, y: %r, phi: %r, theta: %r}" % tuple(run["q0"]), open(sys.argv[2]).read())
assert n == 1
open(sys.argv[3], "w").write(text)
open(sys.argv[3] + ".least", "w").write(repr(run["clearance"]["least"]))
th = study["pbsc_thresholds"]
open(sys.argv[3] + ".thresholds", "w").write("--separation %r --delta-m %r --eps-v %r" % (th["separation"], th["delta_m"], th["eps_v"]))
PY
# shellcheck disable=SC2046
"$pcdgen" simulate "$work/closest.yaml" --controller pbsc $(cat "$work/closest.yaml.thresholds") --t-final 160 --out "$work/closest" --no-plot -q > /dev/null
python3 - "$work/closest/vertical_coin_obstacles_bounded-pbsc.csv" "$work/closest.yaml.least" <<'PY' || fail "bounded run alone"
import csv, math, sys
discs = [((1.35, -0.85), 0.2), ((0.55, -0.25), 0.1)]
least = min(min(math.hypot(float(r["x"]) - cx, float(r["y"]) - cy) - rad - 0.3 for (cx, cy), rad in discs)
            for r in csv.DictReader(open(sys.argv[1])))
assert least > 0 and abs(least - float(open(sys.argv[2]).read())) < 1e-9, least
PY
echo PASS
