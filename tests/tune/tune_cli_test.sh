#!/usr/bin/env bash
# `pcdgen tune` end to end on the vertical coin with a small budget (docs/tuning.md): the tuned
# setting beats the spec's on fresh runs, every candidate the log calls feasible meets every
# constraint (recomputed here from its runs and certification), the outputs are byte-identical
# with 1 and 2 workers, and bad settings are refused with no output.
set -euo pipefail
source "$(dirname "$0")/../cli/common.sh"
spec=$top/tests/tune/specs/vertical_coin_hand_chosen.yaml
common=(--controller pbvc --evaluations 30 --runs 6 --validation-runs 12 --t-final 15 --seed 3 -q)

for w in 1 2; do
  mkdir "$work/w$w"
  "$pcdgen" tune "$spec" "${common[@]}" --workers "$w" --fragment "$work/w$w/f.yaml" --report "$work/w$w/r.md" \
    --log "$work/w$w/l.json" > "$work/out$w.txt" 2> "$work/err$w.txt" || fail "tune --workers $w: $(cat "$work/err$w.txt")"
done
for f in f.yaml r.md l.json r-history.png; do
  cmp -s "$work/w1/$f" "$work/w2/$f" || fail "$f differs between 1 and 2 workers"
done
[ -s "$work/w1/r-history.png" ] || fail "no history plot"

python3 - "$work/w1/l.json" "$work/w1/f.yaml" <<'PY' || fail "the log does not hold what tune promises"
import json, math, sys
log = json.load(open(sys.argv[1]))
q, cands = log["quantile"], log["candidates"]
def quantile(runs, t_final, p):
    t = sorted(r["t_stop"] if r["stopped"] else t_final for r in runs)
    return t[max(1, math.ceil(p * len(t))) - 1]
coords = log["coordinates"]
assert cands[0]["stage"] == "spec" and len(cands) == 31, (cands[0]["stage"], len(cands))
feasible = [c for c in cands if c["feasible"]]
assert feasible, "no feasible candidate"
for c in cands:
    cert = c["certification"]
    # The stop level: the spec's times the product of k'/k over the gains of the potential.
    scale = 1.0
    for k, v in zip(coords, c["values"]):
        if k["scales_potential"]:
            scale *= v / k["spec"]
    assert abs(cert["stop_phi"] - 0.1 * scale) <= 1e-12 * cert["stop_phi"], (cert["stop_phi"], scale)
    assert cert["simulator_stop_phi"] == cert["stop_phi"], "the simulator did not use the scaled level"
    assert len(c["runs"]) == 6 and [r["seed"] for r in c["runs"]] == list(range(1, 7))
    if not c["feasible"]:
        continue
    assert max(r["limited_fraction"] for r in c["runs"]) <= 0.02, c["index"]
    assert all(r["phi_s_final"] <= cert["stop_phi"] for r in c["runs"] if r["stopped"]), c["index"]
    assert c["objective"] == quantile(c["runs"], c["t_final"], q), c["index"]
    for v, k in zip(c["values"], coords):
        assert k["lower"] <= v <= k["upper"], (k["name"], v)
best = cands[log["best"]]
assert best["feasible"] and best["objective"] == min(c["objective"] for c in feasible)
# Held out: the tuned setting is faster than the spec's on runs not used in the search.
v = log["validation"]
assert v["best"]["runs"] == 12 and v["spec"]["runs"] == 12
assert v["best"]["quantile_t_stop"] < v["spec"]["quantile_t_stop"], v
frag = open(sys.argv[2]).read()
assert "stop: {phi: %.17g}" % best["certification"]["stop_phi"] in frag, frag
PY

# PBSC: Theorem 3's thresholds of every candidate from the log's own numbers (εv*' = 2σ(bs')(D −
# 2δm')/(c̄λ̄), εv' < εv*', the strips apart), and the best one against the generator itself: the
# spec with the fragment merged in, generated, has the same D (the scaling argument of
# tune/certification.hpp) and the same εv*, computed from PBSC's own bs (control.pbsc.gains).
"$pcdgen" tune "$spec" --controller pbsc --evaluations 6 --runs 3 --validation-runs 3 --free ks,bs,delta_m -q \
  --fragment "$work/pf.yaml" --log "$work/pl.json" > /dev/null 2> "$work/perr.txt" || fail "tune pbsc: $(cat "$work/perr.txt")"
python3 - "$work/pl.json" "$spec" "$work/pf.yaml" "$work/merged.yaml" <<'PY' || fail "PBSC thresholds"
import json, sys, yaml
log = json.load(open(sys.argv[1]))
spec = yaml.safe_load(open(sys.argv[2]))
bs0 = spec["control"]["gains"]["bs"]
names = [k["name"] for k in log["coordinates"]]
for c in log["candidates"]:
    k = c["certification"]
    v = dict(zip(names, c["values"]))
    assert abs(k["bs_min"] - bs0 * v["bs"]) <= 1e-12 * k["bs_min"]
    assert abs(k["delta_m"] - v["delta_m"] * k["D"]) <= 1e-12 * k["D"] and 0 < k["delta_m"] < k["D"] / 2
    bound = 2 * k["bs_min"] * (k["D"] - 2 * k["delta_m"]) / (k["basis_stretch"] * k["hs_gain"])
    assert abs(k["eps_v_bound"] - bound) <= 1e-12 * bound and k["eps_v"] < k["eps_v_bound"], c["index"]
frag = yaml.safe_load(open(sys.argv[3]))["control"]
# A single controller's search writes its bs (one value per entry) to its own block, with its ks,
# and leaves control.gains, so PBVC's gains stay the spec's.
assert "gains" not in frag and sorted(frag["pbsc"]["gains"]) == ["bs", "ks"], frag
best_values = dict(zip(names, log["candidates"][log["best"]]["values"]))
assert frag["pbsc"]["gains"]["bs"] == [frag["pbsc"]["gains"]["bs"][0]], frag["pbsc"]["gains"]
assert abs(frag["pbsc"]["gains"]["bs"][0] - bs0 * best_values["bs"]) <= 1e-9 * bs0 * best_values["bs"]
spec["control"]["pbsc"].setdefault("gains", {}).update(frag["pbsc"]["gains"])  # bs as a list: its own form
spec["control"]["pbsc"]["stop"]["phi"] = frag["pbsc"]["stop"]["phi"]
spec["control"]["pbsc"]["delta_m"] = frag["pbsc"]["delta_m"]
yaml.safe_dump(spec, open(sys.argv[4], "w"))
best = log["candidates"][log["best"]]["certification"]
open(sys.argv[4] + ".expected", "w").write("%r %r\n" % (best["D"], best["eps_v_bound"]))
PY
"$pcdgen" generate "$work/merged.yaml" -o "$work/gen" > /dev/null 2> "$work/gerr.txt" || fail "merged spec: $(cat "$work/gerr.txt")"
python3 - "$work/gen/vertical_coin/vertical_coin.hpp" "$work/merged.yaml.expected" <<'PY' || fail "the generator's D or εv* differ from tune's"
import re, sys
text = open(sys.argv[1]).read()
D = float(re.search(r"\.manifold_separation = ([0-9.e+-]+)", text).group(1))
bound = float(re.search(r"\.eps_v_bound = ([0-9.e+-]+)", text).group(1))
D0, bound0 = map(float, open(sys.argv[2]).read().split())
assert abs(D - D0) <= 1e-6 * D0, (D, D0)
assert abs(bound - bound0) <= 1e-6 * bound0, (bound, bound0)
PY

# Traction (the coin's traction block: its rim carries N = m g, μ = 0.8): every candidate's runs
# report their fraction of samples beyond μN, the constraint reads the worst run, and a feasible
# candidate meets it. On a floor of μ = 0.3 the spec's own setting slips at the start (its 15 N m
# roll torque needs 8.6 N of the 4.7 N friction gives), so the default limit, the spec's own level,
# is that fraction; and no candidate meets a limit of none.
check_traction() {  # log [expected limit: "spec" or a number]
  python3 - "$1" "$2" <<'PY' || fail "traction constraint in $1"
import json, sys
log = json.load(open(sys.argv[1]))
cands, limit = log["candidates"], log["limits"]["max_traction_fraction"]
worst = lambda c: max(r["traction"]["exceeded_fraction"] for r in c["runs"])
assert all(r["traction"] is not None for c in cands for r in c["runs"]), "a run without traction figures"
expected = worst(cands[0]) if sys.argv[2] == "spec" else float(sys.argv[2])
assert limit == expected, (limit, expected)
for c in cands:
    [k] = [k for k in c["constraints"] if k["name"] == "samples_beyond_traction"]
    assert k["value"] == worst(c) and k["limit"] == limit, (c["index"], k)
    assert k["holds"] == (worst(c) <= limit), (c["index"], k)
    assert not c["feasible"] or k["holds"], c["index"]
    assert all(r["traction"]["peak_ratio"] == "inf" or r["traction"]["peak_ratio"] >= 0 for r in c["runs"])
print(limit, sum(c["feasible"] for c in cands))
PY
}
sed 's/^  mu: 0.8$/  mu: 0.3/' "$spec" > "$work/slippery_coin.yaml"
grep -q '^  mu: 0.3$' "$work/slippery_coin.yaml" || fail "the coin's traction block has moved"
tiny=(--controller pbvc --evaluations 4 --runs 3 --validation-runs 3 --t-final 12 --free ks,kp -q)
"$pcdgen" tune "$spec" "${tiny[@]}" --max-traction-fraction 0 --fragment "$work/tf.yaml" --log "$work/tl.json" \
  --report "$work/tr.md" > /dev/null 2> "$work/terr.txt" || fail "tune with traction: $(cat "$work/terr.txt")"
[ "$(check_traction "$work/tl.json" 0 | cut -d' ' -f2)" -gt 0 ] || fail "no feasible candidate within traction"
grep -qF "samples beyond traction (worst run)" "$work/tr.md" || fail "the report has no traction column"
"$pcdgen" tune "$work/slippery_coin.yaml" "${tiny[@]}" --fragment "$work/sf.yaml" --log "$work/sl.json" \
  > /dev/null 2> "$work/serr.txt" || fail "tune on μ = 0.3: $(cat "$work/serr.txt")"
spec_level=$(check_traction "$work/sl.json" spec | cut -d' ' -f1)
python3 -c "import sys; assert float(sys.argv[1]) > 0" "$spec_level" || fail "the spec's setting does not slip at μ = 0.3"

# Refusals: exit 1 (2 for a malformed number), a message, and no fragment.
refuses() {  # expected-code message args...
  local code=$1 message=$2
  shift 2
  rm -f "$work/bad.yaml"
  set +e
  "$pcdgen" tune "$spec" --evaluations 4 --runs 2 -q --fragment "$work/bad.yaml" "$@" > /dev/null 2> "$work/bad.txt"
  local got=$?
  set -e
  [ "$got" -eq "$code" ] || fail "tune $*: exit $got, expected $code ($(cat "$work/bad.txt"))"
  grep -qF -- "$message" "$work/bad.txt" || fail "tune $*: message lacks '$message': $(cat "$work/bad.txt")"
  [ ! -e "$work/bad.yaml" ] || fail "tune $*: a fragment was written"
}
refuses 1 "the search box of ks is empty" --free ks --range ks=5:5
refuses 1 "--range needs NAME=LO:HI with finite numbers" --free kp --range kp=nan:3
refuses 1 "not a gain the PBVC of vertical_coin uses" --free frobnicate
refuses 1 "usable cores" --workers 1000
# A spec that gives PBSC its own kp: a joint search tunes each controller's kp on its own, the
# shared bs and kd once; a one-controller search has its own bs, kp, kd.
sed 's/^  pbsc:$/  pbsc:\n    gains: {kp: 3}/' "$top/tests/tune/specs/vertical_coin_hand_chosen.yaml" > "$work/own_kp.yaml"
grep -q '^    gains: {kp: 3}$' "$work/own_kp.yaml" || fail "the coin's pbsc block has moved"
spec=$work/own_kp.yaml refuses 1 "(those are: ks, pbvc.w, bs, pbvc.kp, pbsc.kp, kd, pbsc.delta_m)" \
  --controller pbvc,pbsc --free frobnicate
spec=$work/own_kp.yaml refuses 1 "(those are: ks, bs, kp, kd, delta_m)" --controller pbsc --free frobnicate
# PBSC's kp multiplier scales PBSC's own kp (3, not control.gains' 5) and lands in its own block.
"$pcdgen" tune "$work/own_kp.yaml" --controller pbsc --free kp --evaluations 3 --runs 2 --validation-runs 2 -q \
  --fragment "$work/kf.yaml" --log "$work/kl.json" > /dev/null 2> "$work/kerr.txt" || fail "tune own kp: $(cat "$work/kerr.txt")"
python3 - "$work/kl.json" "$work/kf.yaml" <<'PY' || fail "PBSC's own kp"
import json, sys, yaml
log = json.load(open(sys.argv[1]))
frag = yaml.safe_load(open(sys.argv[2]))["control"]
[k] = log["coordinates"]
assert (k["name"], k["owner"], k["entries"]) == ("kp", "pbsc", [3.0]), k
best = log["candidates"][log["best"]]["values"][0]
assert "gains" not in frag and list(frag["pbsc"]["gains"]) == ["kp"], frag
assert abs(frag["pbsc"]["gains"]["kp"][0] - 3 * best) <= 1e-9 * 3 * best, (frag, best)
PY
refuses 2 "quantile" --quantile nan
refuses 2 "factor" --factor 1
# A limit no candidate meets: ks of 300 to 600 asks far beyond the 20 N m rolling torque.
refuses 1 "no candidate of the 4 in the search box meets every constraint and stops: samples_at_limit failed 4 times" --free ks --range ks=300:600 \
  --t-final 2
# A setting that meets the constraints but does not stop (none can in 1 s) is not a result.
refuses 1 "met them but did not stop within t_final at the quantile" --free w --t-final 1
# No sample beyond traction on the slippery floor: the start needs more than μN at any ks, kp.
spec=$work/slippery_coin.yaml refuses 1 "samples_beyond_traction failed 5 times" --free ks,kp --t-final 6 \
  --max-limited-fraction 0.5 --max-traction-fraction 0
refuses 2 "max-traction-fraction" --max-traction-fraction 1.5
echo "tune_cli: ok"
