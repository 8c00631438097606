#!/usr/bin/env bash
# `pcdgen simulate --plant mujoco` through the real command line: the coin converges on MuJoCo and
# its summary has the plant's keys; low friction shows slip; an MJCF without a mapped joint, a
# spec without a plant block and --friction without the plant are refused with no output. One
# simulator is compiled (the refusals reuse it from the cache or stop before compiling).
set -euo pipefail
source "$(dirname "$0")/../cli/common.sh"
export PCDGEN_CACHE_DIR="$work/cache"

"$pcdgen" simulate "$top/systems/vertical_coin.yaml" --plant mujoco --controller pbvc --t-final 8 --out "$work/out" \
  --no-plot -q > "$work/run.txt" 2> "$work/run.err" || fail "mujoco run failed: $(cat "$work/run.err")"
grep -q "converged = yes" "$work/run.txt" || fail "coin PBVC did not converge on MuJoCo: $(cat "$work/run.txt")"
grep -q "^MuJoCo plant: slip peak" "$work/run.txt" || fail "no slip line: $(cat "$work/run.txt")"
python3 - "$work/out/vertical_coin-pbvc-mujoco.json" <<'PY' || fail "summary: $(cat "$work/out/vertical_coin-pbvc-mujoco.json")"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["plant"]["kind"] == "mujoco" and s["plant"]["timestep"] == 0.001 and s["plant"]["friction"] == 0.8
assert s["converged"] is True and s["mujoco_unstable"] is False
# The residual is MuJoCo's own: not zero (no constraint is imposed), small at mu = 0.8.
assert 0 < s["max_constraint_residual"] < 0.05, s["max_constraint_residual"]
assert 0 < s["slip"]["peak"] < 0.05 and s["slip"]["geoms"] == ["rim"]
assert s["friction_cone"]["fraction_at_cone"] == 0
assert [i["name"] for i in s["inputs"]] == ["u_roll", "u_steer"]
PY
[ "$(head -1 "$work/out/vertical_coin-pbvc-mujoco.csv" | cut -d, -f1-5)" = "t,x,y,phi,theta" ] || fail "CSV header"

"$pcdgen" simulate "$top/systems/vertical_coin.yaml" --plant mujoco --friction 0.1 --t-final 8 --out "$work/low" \
  --no-plot > "$work/low.txt" 2> "$work/low.err" || true
grep -q "simulator from cache" "$work/low.err" || fail "--friction recompiled: $(cat "$work/low.err")"
python3 - "$work/low/vertical_coin-pbvc-mujoco.json" <<'PY' || fail "low friction: $(cat "$work/low/vertical_coin-pbvc-mujoco.json")"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["plant"]["friction"] == 0.1
assert s["slip"]["fraction"] > 0 and s["slip"]["peak"] > 0.1 and s["friction_cone"]["fraction_at_cone"] > 0
PY

# The same spec beside an MJCF whose roll joint has another name: the simulator is the cached one,
# and the error names the spec's line of the mapping.
mkdir -p "$work/robot/mjcf"
cp "$top/systems/vertical_coin.yaml" "$work/robot/"
sed 's/"coin_roll"/"coin_rolling"/' "$top/systems/mjcf/vertical_coin.xml" > "$work/robot/mjcf/vertical_coin.xml"
line=$(grep -n "coin_roll" "$work/robot/vertical_coin.yaml" | cut -d: -f1)
status=0
"$pcdgen" simulate "$work/robot/vertical_coin.yaml" --plant mujoco --out "$work/bad" --no-plot -q > /dev/null \
  2> "$work/bad.err" || status=$?
[ "$status" -eq 1 ] || fail "a missing joint: exit $status, $(cat "$work/bad.err")"
grep -q "vertical_coin.yaml:$line:[0-9]*: error: no joint 'coin_roll' in" "$work/bad.err" \
  || fail "missing joint not located: $(cat "$work/bad.err")"
[ ! -e "$work/bad" ] || fail "output written for a refused plant"

# A copy of the spec without its MJCF: refused at plant.mjcf's line before anything is built.
mkdir -p "$work/alone"
cp "$top/systems/vertical_coin.yaml" "$work/alone/"
line=$(grep -n "mjcf:" "$work/alone/vertical_coin.yaml" | cut -d: -f1)
status=0
"$pcdgen" simulate "$work/alone/vertical_coin.yaml" --plant mujoco --out "$work/bad" -q 2> "$work/alone.err" || status=$?
[ "$status" -eq 1 ] && grep -q "vertical_coin.yaml:$line:[0-9]*: error: 'plant.mjcf': cannot open" "$work/alone.err" \
  || fail "a missing MJCF: exit $status, $(cat "$work/alone.err")"
status=0
# Every spec of systems/ has a plant block now: the coin's copy without it.
mkdir -p "$work/none"
awk '/^plant:/ { skip = 1; next } skip && /^[^ ]/ { skip = 0 } !skip' "$top/systems/vertical_coin.yaml" \
  > "$work/none/vertical_coin.yaml"
! grep -q "mjcf:" "$work/none/vertical_coin.yaml" || fail "the copy still has its plant block"
"$pcdgen" simulate "$work/none/vertical_coin.yaml" --plant mujoco --out "$work/bad" -q 2> "$work/none.err" || status=$?
[ "$status" -eq 1 ] && grep -q "needs the spec's 'plant' block" "$work/none.err" || fail "no plant block: $(cat "$work/none.err")"
# The experiment's simulation.realism: refused at its line before any compile, unless --no-realism.
status=0
line=$(grep -n "^  realism:" "$top/systems/wmr_experiment3.yaml" | cut -d: -f1)
"$pcdgen" simulate "$top/systems/wmr_experiment3.yaml" --plant mujoco --out "$work/bad" -q 2> "$work/realism.err" || status=$?
# (located at the block: its key's line or its first entry's)
[ "$status" -eq 1 ] && grep -Eq "wmr_experiment3.yaml:($line|$((line + 1))):[0-9]+: error: 'simulation.realism' is the built-in plant's.*--no-realism" \
  "$work/realism.err" || fail "realism with --plant mujoco: exit $status, $(cat "$work/realism.err")"
status=0
"$pcdgen" simulate "$top/systems/vertical_coin.yaml" --friction 0.5 --out "$work/bad" -q 2> "$work/friction.err" || status=$?
[ "$status" -eq 1 ] && grep -q "needs --plant mujoco" "$work/friction.err" || fail "--friction alone: $(cat "$work/friction.err")"
[ ! -e "$work/bad" ] || fail "output written for a refused run"
# --friction as an attacker gives it: a usage error (exit 2) before anything is read or built.
for value in nan inf -inf 0 -1 11 1e400 abc ""; do
  status=0
  "$pcdgen" simulate "$top/systems/vertical_coin.yaml" --plant mujoco --friction "$value" --out "$work/bad" -q \
    2> "$work/value.err" || status=$?
  [ "$status" -eq 2 ] || fail "--friction '$value': exit $status, $(cat "$work/value.err")"
done
[ ! -e "$work/bad" ] || fail "output written for a refused --friction"
echo "passed"
