#!/usr/bin/env bash
# `pcdgen tune --controller pbvc,pbsc` (one search over both controllers' gains) and
# `--switching-candidates N` (PBSC's switching set as a search variable) on the vertical coin with
# a small budget (docs/tuning.md). Joint: one value per shared gain in the fragment, both
# controllers' constraints for every candidate (feasibility and the objective recomputed here from
# the runs), byte-identical outputs with 1 and 2 workers, and the larger relative quantile better
# than the spec's on held-out runs. Switching sets: at least two sets, each certified with its own
# D, which matches `pcdgen design`'s separation of that set computed on its own.
set -euo pipefail
source "$(dirname "$0")/../cli/common.sh"
spec=$top/tests/tune/specs/vertical_coin_hand_chosen.yaml
common=(--controller pbvc,pbsc --evaluations 30 --runs 4 --validation-runs 8 --t-final 30 --seed 2 -q)

for w in 1 2; do
  mkdir "$work/w$w"
  nice "$pcdgen" tune "$spec" "${common[@]}" --workers "$w" --fragment "$work/w$w/f.yaml" --report "$work/w$w/r.md" \
    --log "$work/w$w/l.json" > "$work/out$w.txt" 2> "$work/err$w.txt" || fail "tune --workers $w: $(cat "$work/err$w.txt")"
done
for f in f.yaml r.md l.json; do
  cmp -s "$work/w1/$f" "$work/w2/$f" || fail "$f differs between 1 and 2 workers"
done

python3 - "$work/w1/l.json" "$work/w1/f.yaml" "$work/w1/r.md" <<'PY' || fail "joint tuning does not hold what it promises"
import json, math, sys, yaml
log = json.load(open(sys.argv[1]))
frag = yaml.safe_load(open(sys.argv[2]))["control"]
report = open(sys.argv[3]).read()
q, cands, coords = log["quantile"], log["candidates"], log["coordinates"]
def quantile(runs, t_final, p):
    t = sorted(r["t_stop"] if r["stopped"] else t_final for r in runs)
    return t[max(1, math.ceil(p * len(t))) - 1]
# The coin's ks (in ϕs, used by both), bs, kp, kd are shared; w (PBVC's profile) and δm are own.
owners = {k["name"]: k["owner"] for k in coords}
assert owners == {"ks": "", "bs": "", "kp": "", "kd": "", "pbvc.w": "pbvc", "pbsc.delta_m": "pbsc"}, owners
# The fragment: one value per shared gain, in control.gains, none of them per controller.
assert sorted(frag["gains"]) == ["bs", "kd", "kp", "ks"], frag["gains"]
assert isinstance(frag["gains"]["ks"], (int, float)) and len(frag["gains"]["bs"]) == 1, frag["gains"]
assert frag["pbvc"].get("gains", {}).keys() == {"w"}, frag["pbvc"]
assert "gains" not in frag["pbsc"] and 0 < frag["pbsc"]["delta_m"], frag["pbsc"]
best = cands[log["best"]]
v = dict(zip([k["name"] for k in coords], best["values"]))
assert abs(frag["gains"]["ks"] - v["ks"]) <= 1e-9 * v["ks"] and abs(frag["pbvc"]["gains"]["w"] - v["pbvc.w"]) <= 1e-9 * v["pbvc.w"]
assert abs(frag["gains"]["bs"][0] - 10 * v["bs"]) <= 1e-9 * 10 * v["bs"]
for c in ("pbvc", "pbsc"):  # ϕs = ks/2·|s|²: the stop level scales with the shared ks, for both
    assert abs(frag[c]["stop"]["phi"] - 0.1 * v["ks"] / 10) <= 1e-12, (c, frag[c]["stop"])
expected = {"pbvc": {"samples_at_limit", "samples_beyond_traction", "stop_level", "ends_in_stop_set"}}
expected["pbsc"] = expected["pbvc"] | {"strips_apart", "eps_v_below_bound"}
units = {c: log["comparisons"][c]["spec_quantile_t_stop"] for c in ("pbvc", "pbsc")}
assert len(cands) == 31 and cands[0]["stage"] == "spec"
for c in cands:
    parts = {o["controller"]: o for o in c["controllers"]}
    assert sorted(parts) == ["pbsc", "pbvc"], c["index"]
    for name, o in parts.items():
        if not o["certification"]["available"]:
            continue
        assert {k["name"] for k in o["constraints"]} == expected[name], (c["index"], name)
        assert [r["seed"] for r in o["runs"]] == [1, 2, 3, 4], (c["index"], name)  # the same seeds for both
        assert o["feasible"] == all(k["holds"] for k in o["constraints"])
        assert o["quantile_t_stop"] == quantile(o["runs"], o["t_final"], q)
        if o["feasible"]:
            assert max(r["limited_fraction"] for r in o["runs"]) <= 0.02
    assert c["feasible"] == all(o["feasible"] for o in parts.values()), c["index"]
    if c["feasible"]:
        rel = max(parts[n]["quantile_t_stop"] / units[n] for n in parts)
        assert abs(c["objective"] - rel) <= 1e-12 * rel, (c["index"], c["objective"], rel)
assert units["pbvc"] == cands[0]["controllers"][0]["quantile_t_stop"]
assert best["feasible"] and best["objective"] == min(c["objective"] for c in cands if c["feasible"])
# Held out (seeds 5 … 12): the larger of the two relative quantiles, the objective, is below 1,
# the spec's setting's; each controller's row is in the report.
val = {n: log["comparisons"][n]["validation"] for n in units}
rel = max(val[n]["best"]["quantile_t_stop"] / val[n]["spec"]["quantile_t_stop"] for n in val)
print("held-out relative quantile", rel, {n: (val[n]["spec"]["quantile_t_stop"], val[n]["best"]["quantile_t_stop"]) for n in val})
assert rel < 1, val
for who in ("PBVC spec", "PBVC tuned", "PBSC spec", "PBSC tuned"):
    assert report.count("| %s | fresh" % who) == 1, who
PY

# Switching sets: two of design's D-optimal candidate sets, each generated and certified on its own.
# The coin's ϕs is isotropic in x, y, so its D-optimal sets (evenly spaced θ, any rotation) all
# have the same D; with ϕs weighting y 4 times, rotations of the set are no longer alike.
sed 's#^  potential: ks/2\*(x^2 + y^2 + phi^2)#  potential: ks/2*(x^2 + 4*y^2 + phi^2)#' "$spec" > "$work/anisotropic_coin.yaml"
grep -qF '4*y^2' "$work/anisotropic_coin.yaml" || fail "the coin's potential has moved"
spec=$work/anisotropic_coin.yaml
nice "$pcdgen" tune "$spec" --controller pbsc --switching-candidates 2 --evaluations 3 --runs 2 --validation-runs 2 \
  --free ks,delta_m --t-final 30 -q --fragment "$work/sf.yaml" --log "$work/sl.json" --report "$work/sr.md" \
  > /dev/null 2> "$work/serr.txt" || fail "tune --switching-candidates: $(cat "$work/serr.txt")"
"$pcdgen" design "$spec" --no-profile --json "$work/design.json" -q 2> "$work/derr.txt" || fail "design: $(cat "$work/derr.txt")"
python3 - "$work/sl.json" "$work/design.json" "$spec" "$work" "$work/sf.yaml" <<'PY' || fail "switching sets"
import json, sys, yaml
log, design = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
spec, work = yaml.safe_load(open(sys.argv[3])), sys.argv[4]
sets, mine = log["switching_sets"], design["switching_set"]["candidates"]
assert len(sets) == 2 and len(mine) >= 2, (len(sets), len(mine))
for s, d in zip(sets, mine):  # design's sets, in design's order
    assert [p["theta"] for p in s["points"]] == [p["theta"] for p in d["points"]], (s["points"], d["points"])
    assert not s["refused"] and s["tuned"], s
    # Every candidate of the set is certified with the set's own D.
    assert s["candidates"] and all(c["D"] == s["D"] for c in s["candidates"]), s["index"]
    # Each set as the spec's own, to `pcdgen design` on its own: its separation D is the set's.
    spec["control"]["pbsc"]["switching"] = [{"theta": p["theta"]} for p in s["points"]]
    path = "%s/set%d.yaml" % (work, s["index"])
    yaml.safe_dump(spec, open(path, "w"))
    open(path + ".D", "w").write(repr(s["D"]))
assert abs(sets[0]["D"] - sets[1]["D"]) > 1e-2 * max(s["D"] for s in sets), [s["D"] for s in sets]
chosen = [s for s in sets if s["chosen"]]
assert len(chosen) == 1 and chosen[0]["objective"] == min(s["objective"] for s in sets)
frag = yaml.safe_load(open(sys.argv[5]))["control"]["pbsc"]
assert len(frag["switching"]) == len(chosen[0]["points"]), frag
assert all(abs(a["theta"] - b["theta"]) <= 1e-9 * max(1, abs(b["theta"])) for a, b in zip(frag["switching"], chosen[0]["points"])), frag
PY
for i in 1 2; do
  "$pcdgen" design "$work/set$i.yaml" --no-profile --json "$work/d$i.json" -q 2> "$work/d$i.txt" || fail "design set $i: $(cat "$work/d$i.txt")"
  python3 - "$work/d$i.json" "$work/set$i.yaml.D" <<'PY' || fail "set $i: tune's D is not design's"
import json, sys
D = json.load(open(sys.argv[1]))["separation"]["spec"]["D"]
mine = float(open(sys.argv[2]).read())
assert abs(D - mine) <= 1e-5 * D, (D, mine)  # the generator keeps D to 6 significant digits
PY
done

# Refusals: no fragment.
rm -f "$work/bad.yaml"
if "$pcdgen" tune "$spec" --controller pbvc --switching-candidates 2 --evaluations 2 --runs 1 -q \
  --fragment "$work/bad.yaml" 2> "$work/bad.txt"; then fail "--switching-candidates without PBSC was accepted"; fi
grep -qF "the switching set is PBSC's" "$work/bad.txt" || fail "message: $(cat "$work/bad.txt")"
if "$pcdgen" tune "$spec" --controller pbvc,pbvc --evaluations 2 --runs 1 -q --fragment "$work/bad.yaml" \
  2> "$work/bad.txt"; then fail "--controller pbvc,pbvc was accepted"; fi
grep -qF "names pbvc twice" "$work/bad.txt" || fail "message: $(cat "$work/bad.txt")"
[ ! -e "$work/bad.yaml" ] || fail "a refused tuning wrote a fragment"
echo "tune_joint: ok"
