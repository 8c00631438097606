#!/usr/bin/env bash
# `pcdgen simulate` and `pcdgen generate` through the real command line: output files and their
# columns, the build cache, refusal of β ≠ 0 and of bad input without partial output.
set -euo pipefail
source "$(dirname "$0")/common.sh"
export PCDGEN_CACHE_DIR="$work/cache"

"$pcdgen" simulate "$top/systems/vertical_coin.yaml" --controller pbvc --t-final 10 --out "$work/out" -q > "$work/first.txt" 2> "$work/first.err"
grep -q "converged = yes" "$work/first.txt" || fail "coin PBVC did not converge in 10 s: $(cat "$work/first.txt")"
header=$(head -1 "$work/out/vertical_coin-pbvc.csv")
expected="t,x,y,phi,theta,dx,dy,dphi,dtheta,nu_s1,phi_s,kappa_s,V_s,sigma,us1,ur1,tau_x,tau_y,tau_phi,tau_theta,u_roll,u_steer,u_cmd_u_roll,u_cmd_u_steer,omega_u_roll,omega_u_steer"
[ "$header" = "$expected" ] || fail "CSV header is '$header'"
# The column schema beside it: one field per CSV column, in order, with the units the spec's
# `units` block gives (x, y in m; phi in rad; the inputs in N m) and the ones that follow by power.
python3 - "$work/out/vertical_coin-pbvc.schema.json" "$header" <<'PY' || fail "column schema: $(cat "$work/out/vertical_coin-pbvc.schema.json")"
import json, sys
fields = json.load(open(sys.argv[1]))["fields"]
assert [f["name"] for f in fields] == sys.argv[2].split(","), [f["name"] for f in fields]
unit = {f["name"]: f["unit"] for f in fields}
expected = {"t": "s", "x": "m", "y": "m", "phi": "rad", "theta": "rad", "dx": "m/s", "dtheta": "rad/s",
            "tau_x": "N", "tau_theta": "N m", "ur1": "N m", "u_roll": "N m", "u_cmd_u_steer": "N m",
            "omega_u_roll": "rad/s", "phi_s": None, "nu_s1": None}
for name, u in expected.items():
    assert unit[name] == u, (name, unit[name], u)
assert {f["name"]: f["type"] for f in fields}["sigma"] == "integer"
PY
rows=$(($(wc -l < "$work/out/vertical_coin-pbvc.csv") - 1))
[ "$rows" -eq 10001 ] || fail "expected 10001 rows (one per 1 ms sample over 10 s), got $rows"
# The summary as JSON (runtime/pcdgen/simulation_json.hpp), not as text: its keys and values.
python3 - "$work/out/vertical_coin-pbvc.json" <<'PY' || fail "summary: $(cat "$work/out/vertical_coin-pbvc.json")"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["converged"] is True and s["t_stop"] is not None, "not converged"
for key in ("phi_s_final", "error_final", "error_r_max", "switching_times", "pbsc_thresholds", "samples"):
    assert key in s, key
assert s["zero_order_hold"] is True
assert [i["name"] for i in s["inputs"]] == ["u_roll", "u_steer"]
# The tuned coin (systems/vertical_coin.yaml) saturates briefly at the start: within the 2 % of
# the spec's 40 s of samples (40 001) that `pcdgen tune` allows (this run is 10 s, so its own
# fraction is 4× larger), and the applied inputs within the spec's 20 N m.
assert all(0 <= i["limited_fraction"] * s["samples"] <= 0.02 * 40001 and i["peak_u_cmd"] > 0
           and i["peak_u"] <= 20 * (1 + 1e-12) for i in s["inputs"]), s["inputs"]
PY
if command -v gnuplot > /dev/null; then
  [ -s "$work/out/vertical_coin-pbvc.png" ] || fail "no plot"
fi
ls "$work/out" | grep -q tmp && fail "temporary files left behind"

# A second run reuses the compiled simulator.
"$pcdgen" simulate "$top/systems/vertical_coin.yaml" --controller pbsc --t-final 2 --out "$work/out" --no-plot > "$work/second.txt" 2> "$work/second.err"
grep -q "simulator from cache" "$work/second.err" || fail "second run recompiled: $(cat "$work/second.err")"
# Cut short, PBSC says which of Theorem 3's conditions its last state failed.
grep -Eq "^PBSC had not stopped at t = 2 s \(σ = [0-9]+, ϕs = [0-9.e+-]+\): .* > (εv|δm) = " "$work/second.txt" \
  || fail "no reason for the unfinished PBSC run: $(cat "$work/second.txt")"
python3 -c 'import json, sys; sys.exit(json.load(open(sys.argv[1]))["controller"] != "pbsc")' \
  "$work/out/vertical_coin-pbsc.json" || fail "PBSC summary missing"

# The cancellation baseline of eq. (32) (Sec. IV-D): the same outputs, under PBVC's
# stopping rule, from the same cached simulator.
"$pcdgen" simulate "$top/systems/vertical_coin.yaml" --controller cancellation --t-final 10 --out "$work/out" -q \
  > "$work/cancellation.txt" 2> "$work/cancellation.err" || fail "cancellation run: $(cat "$work/cancellation.err")"
grep -q "vertical_coin cancellation: converged = yes" "$work/cancellation.txt" \
  || fail "coin cancellation did not converge in 10 s: $(cat "$work/cancellation.txt")"
[ "$(head -1 "$work/out/vertical_coin-cancellation.csv")" = "$expected" ] || fail "cancellation CSV header"
[ $(($(wc -l < "$work/out/vertical_coin-cancellation.csv") - 1)) -eq 10001 ] || fail "cancellation CSV rows"
python3 - "$work/out/vertical_coin-cancellation.json" <<'PY' || fail "cancellation summary: $(cat "$work/out/vertical_coin-cancellation.json")"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["controller"] == "cancellation", s["controller"]
assert s["converged"] is True and s["t_stop"] is not None and s["status"] == "ok"
PY
if command -v gnuplot > /dev/null; then
  [ -s "$work/out/vertical_coin-cancellation.png" ] || fail "no cancellation plot"
fi
# A controller that does not exist: a usage error naming the three, nothing written.
set +e
"$pcdgen" simulate "$top/systems/vertical_coin.yaml" --controller lqr --out "$work/lqr" > /dev/null 2> "$work/lqr.err"
code=$?
set -e
[ "$code" -eq 2 ] || fail "--controller lqr exit code $code"
grep -q "lqr not in {pbvc,pbsc,cancellation,adaptive-pbvc,robust-pbsc}" "$work/lqr.err" || fail "--controller lqr message: $(cat "$work/lqr.err")"
[ ! -e "$work/lqr" ] || fail "output directory created for a bad controller"

# Sampled control at 240 Hz: one row per control sample.
"$pcdgen" simulate "$top/systems/vertical_coin.yaml" --rate 240 --dt 1e-3 --t-final 1 --out "$work/rate" --no-plot -q > /dev/null
# 1/240 s is not a multiple of 1 ms: the step is shortened so a whole number of steps fits a sample.
[ $(($(wc -l < "$work/rate/vertical_coin-pbvc.csv") - 1)) -eq 241 ] || fail "expected 241 rows at 240 Hz over 1 s"

# β ≠ 0: no controller is generated unless asked for explicitly.
cat > "$work/coupled.yaml" <<'SPEC'
system: wmr_coupled
parameters: {m: 1.0, Ic: 0.1, a: 0.3}
coordinates: {s: [x, y], r: [theta]}
kinetic_energy: m/2*(dx^2 + dy^2) + a*dx*dtheta + Ic/2*dtheta^2
constraints: [sin(theta)*dx - cos(theta)*dy]
actuation: {inputs: [f, tq], tau: {x: cos(theta)*f, y: sin(theta)*f, theta: tq}}
control: {target: {x: 0, y: 0, theta: 0}, gains: {ks: 1, bs: 1, kp: 1, kd: 1}}
SPEC
if "$pcdgen" generate "$work/coupled.yaml" -o "$work/gen" 2> "$work/coupled.err"; then fail "generated a controller with β ≠ 0"; fi
grep -q "β ≠ 0" "$work/coupled.err" || fail "β ≠ 0 refusal message: $(cat "$work/coupled.err")"
[ ! -e "$work/gen" ] || [ -z "$(ls -A "$work/gen")" ] || fail "partial output after a refused generation"
"$pcdgen" generate "$work/coupled.yaml" -o "$work/gen" --allow-geometric-phase -q
grep -q "geometric_phase_free = false" "$work/gen/wmr_coupled/wmr_coupled.hpp" || fail "flag not stamped"

# Bad input: exit 1, a located error, nothing written.
printf 'system: broken\ncoordinates: {s: [x], r: [th]}\nkinetic_energy: m*dx^2\nconstraints: []\n' > "$work/bad.yaml"
set +e
"$pcdgen" simulate "$work/bad.yaml" --out "$work/bad_out" 2> "$work/bad.err"
code=$?
set -e
[ "$code" -eq 1 ] || fail "bad spec exit code $code"
grep -q "bad.yaml:3:17: error: undefined symbol 'm'" "$work/bad.err" || fail "bad spec message: $(cat "$work/bad.err")"
[ ! -e "$work/bad_out" ] || fail "output directory created for a bad spec"
echo "simulate/generate CLI: all checks passed"
