#!/usr/bin/env bash
# realism's parameter spread and the spec's `spread: false` (docs/spec-format.md, parameters):
# an excluded parameter keeps its value in the plant while the others are perturbed, the summary
# JSON and the text name what was perturbed, and excluding one leaves the others' draws as they
# were (one draw per parameter either way). Compiles two simulators of the coin (a private cache).
set -uo pipefail
source "$(dirname "$0")/common.sh"
export PCDGEN_CACHE_DIR="$work/cache"
coin="$top/systems/vertical_coin.yaml"
# The coin with its rolling radius known exactly (a measured dimension, as g is a constant).
sed 's/^  rho: {value: 1.0, unit: m, description: rolling radius (the paper.s r)}/  rho: {value: 1.0, unit: m, description: rolling radius, spread: false}/' \
  "$coin" > "$work/coin_kept.yaml"
grep -q "spread: false" "$work/coin_kept.yaml" || fail "the test spec was not made"
run() {  # run SPEC OUT: a short realism run with a 30 % spread
  "$pcdgen" simulate "$1" --param-spread 0.3 --t-final 0.2 --no-plot --out "$2" -q > "$2.txt" 2> "$2.err" ||
    fail "simulate $1: $(cat "$2.err")"
}
run "$work/coin_kept.yaml" "$work/kept"
run "$coin" "$work/all"
python3 - "$work/kept/vertical_coin-pbvc.json" "$work/all/vertical_coin-pbvc.json" "$work/coin_kept.yaml" << 'PY' || fail "summaries"
import hashlib, json, sys
kept, everything = (json.load(open(p)) for p in sys.argv[1:3])
# The simulator's stamp is the spec file's SHA-256, as everywhere.
if kept["spec_hash"] != hashlib.sha256(open(sys.argv[3], "rb").read()).hexdigest():
    sys.exit("param spread: spec_hash %r is not the spec's SHA-256" % kept["spec_hash"])
nominal = {"m": 2.0, "J": 1.5, "Ih": 0.2, "rho": 1.0}   # vertical_coin.yaml's values
def check(ok, what):
    if not ok:
        sys.exit("param spread: " + what)
check(kept["parameter_spread"] == 0.3 and everything["parameter_spread"] == 0.3, "the spread is not reported")
check(kept["spread_parameters"] == ["m", "J", "Ih"], "perturbed, with rho kept: %r" % kept["spread_parameters"])
check(everything["spread_parameters"] == ["m", "J", "Ih", "rho"], "perturbed: %r" % everything["spread_parameters"])
plant_kept, plant_all = kept["plant_parameters"], everything["plant_parameters"]
check(plant_kept["rho"] == nominal["rho"], "the excluded rho was perturbed: %r" % plant_kept["rho"])
check(plant_all["rho"] != nominal["rho"], "rho was not perturbed without the exclusion")
for name in ("m", "J", "Ih"):
    factor = plant_kept[name] / nominal[name]
    check(factor != 1.0 and 0.7 <= factor <= 1.3, "%s: plant/nominal = %r, not within 1 ± 0.3" % (name, factor))
    # The same seed gives the same draw for each parameter, whatever is excluded.
    check(plant_kept[name] == plant_all[name], "%s's draw changed when rho was excluded" % name)
PY
grep -q "parameter spread ±0.3: perturbed m, J, Ih; kept nominal (spread: false) rho" "$work/kept.txt" ||
  fail "simulate does not say what the spread perturbs: $(cat "$work/kept.txt")"
grep -q "kept nominal (spread: false) none" "$work/all.txt" || fail "text without exclusions: $(cat "$work/all.txt")"
# Without realism nothing is perturbed and nothing is said.
"$pcdgen" simulate "$work/coin_kept.yaml" --t-final 0.2 --no-plot --out "$work/plain" -q > "$work/plain.txt" || fail "plain run"
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); sys.exit(s["spread_parameters"] != [] or s["plant_parameters"] is not None)' \
  "$work/plain/vertical_coin-pbvc.json" || fail "a run without realism reports perturbed parameters"
! grep -q "parameter spread" "$work/plain.txt" || fail "a run without a spread talks of one"
# A value that is not a boolean: a located error, nothing written.
sed 's/spread: false/spread: maybe/' "$work/coin_kept.yaml" > "$work/bad.yaml"
"$pcdgen" analyze "$work/bad.yaml" --json "$work/bad.json" 2> "$work/bad.err"
[ $? -eq 1 ] && grep -Eq "bad.yaml:[0-9]+:[0-9]+: error: 'parameters.rho.spread' must be true or false, not 'maybe'" "$work/bad.err" ||
  fail "spread: maybe: $(cat "$work/bad.err")"
[ ! -e "$work/bad.json" ] || fail "a report was written for a bad spec"
echo "param spread: all checks passed"
