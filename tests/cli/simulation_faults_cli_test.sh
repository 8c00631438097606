#!/usr/bin/env bash
# Simulation faults end to end: a coin with absurd damping (bs = 1e200, ideal actuators) diverges;
# `pcdgen simulate` exits 4 naming the fault, the summary holds the fault's kind, time and state,
# the CSV holds finite rows only. The simulator itself, run directly: without a divergence bound the
# state overflows (a non-finite fault), and with a bound below the initial state the fault is at
# t = 0 with the spec's q0.
set -uo pipefail
source "$(dirname "$0")/common.sh"
export PCDGEN_CACHE_DIR="$work/cache"
sed -e '/^  actuators:$/,+2d' -e 's/bs: [0-9.e+-]*,/bs: 1e200,/' -e 's/bs: \[[0-9.e+-]*\]/bs: [1e200]/g' \
  -e 's/^system: vertical_coin/system: coin_absurd/' \
  "$top/systems/vertical_coin.yaml" > "$work/coin_absurd.yaml"
grep -q "bs: 1e200" "$work/coin_absurd.yaml" && ! grep -q "torque_limit" "$work/coin_absurd.yaml" ||
  fail "could not make the absurd spec"
no_garbage() {  # a CSV with a header and finite numbers only
  [ -s "$1" ] || fail "$1 is empty"
  if grep -qi "nan\|inf" "$1"; then fail "$1 holds non-finite values"; fi
}
json_check() {  # file, python expression on `s` (the summary) that must hold
  python3 -c "import json, sys; s = json.load(open(sys.argv[1])); sys.exit(0 if ($2) else 1)" "$1" ||
    fail "$1: not ($2): $(cat "$1")"
}

"$pcdgen" simulate "$work/coin_absurd.yaml" --t-final 5 --out "$work/out" --no-plot > "$work/sim.out" 2> "$work/sim.err"
code=$?
[ "$code" -eq 4 ] || fail "absurd gains: exit $code (expected 4): $(cat "$work/sim.err")"
grep -q "pcdgen: simulation stopped: divergence" "$work/sim.err" || fail "no stop message: $(cat "$work/sim.err")"
grep -q "simulate: stopped at t = [0-9.]* s: divergence (the state left the bound) ([0-9.e+]* > 1e+06)" "$work/sim.err" ||
  fail "no located fault on stderr: $(cat "$work/sim.err")"
grep -q "  q = \[" "$work/sim.err" || fail "no state on stderr: $(cat "$work/sim.err")"
json="$work/out/coin_absurd-pbvc.json"
csv="$work/out/coin_absurd-pbvc.csv"
no_garbage "$csv"
json_check "$json" 's["status"].startswith("divergence") and s["converged"] is False'
json_check "$json" 's["fault"]["kind"] == "divergence" and s["fault"]["t"] > 0 and len(s["fault"]["q"]) == 4'
json_check "$json" 'len(s["fault"]["v"]) == 2 and s["fault"]["value"] > s["fault"]["limit"] == 1e6'
# The fault's time is the CSV's last row, and its q that row's coordinates.
last=$(tail -1 "$csv")
json_check "$json" "abs(s['fault']['t'] - float('${last%%,*}')) < 1e-6"
json_check "$json" "all(abs(a - float(b)) <= 1e-8 * (1 + abs(a)) for a, b in zip(s['fault']['q'], '$last'.split(',')[1:5]))"

binary=$(sed -n 's/^pcdgen: compiled simulator: //p' "$work/sim.err")
[ -x "$binary" ] || fail "no simulator binary named on stderr: $(cat "$work/sim.err")"
"$binary" --controller pbvc --t-final 5 --divergence-bound inf --csv "$work/nan.csv" --json "$work/nan.json" \
  2> "$work/nan.err"
code=$?
[ "$code" -eq 4 ] || fail "overflow: exit $code: $(cat "$work/nan.err")"
grep -q "simulate: stopped at t = [0-9.]* s: non-finite value" "$work/nan.err" || fail "overflow: $(cat "$work/nan.err")"
no_garbage "$work/nan.csv"
json_check "$work/nan.json" 's["fault"]["kind"] == "non-finite value" and s["status"] == "non-finite value"'
json_check "$work/nan.json" 'all(v is not None for v in s["fault"]["q"] + s["fault"]["v"])'
# A state that large has ϕs = inf: the summary says null (valid JSON), never "nan" or "inf".
if grep -qiw "nan\\|inf\\|-inf" "$work/nan.json"; then fail "non-finite numbers in the summary"; fi

"$binary" --controller pbsc --divergence-bound 0.9 --csv "$work/t0.csv" --json "$work/t0.json" 2> "$work/t0.err"
[ $? -eq 4 ] || fail "bound below q0: $(cat "$work/t0.err")"
json_check "$work/t0.json" 's["fault"]["kind"] == "divergence" and s["fault"]["t"] == 0 and s["status_time"] == 0'
json_check "$work/t0.json" 's["fault"]["q"] == [1, -1, 0.5, 0] and s["fault"]["value"] == 1 and s["fault"]["limit"] == 0.9'
[ "$(wc -l < "$work/t0.csv")" -eq 2 ] || fail "bound below q0: the CSV should hold the header and the t = 0 row"

"$binary" --controller pbvc --divergence-bound 0 --json "$work/x.json" 2> "$work/usage.err"
[ $? -eq 2 ] || fail "--divergence-bound 0 accepted"
echo "simulation faults CLI: all checks passed"
