#!/usr/bin/env bash
# Numbers as an attacker gives them (NaN, ±inf, out of range, run lengths whose sample count
# overflows) to every command's number options and to a spec's simulation block; Monte Carlo runs
# with the options they are given; free text in a spec that would forge report structure or drive
# a terminal. Every refusal is checked for its exit code, its message and that nothing is written.
# The coin's simulator comes from the coin_simulator fixture (copied, not compiled).
set -euo pipefail
source "$(dirname "$0")/common.sh"
export PCDGEN_TEST_PREBUILT=$3
export PCDGEN_CACHE_DIR="$work/cache" CXX="$top/tests/cli/copying_cxx.sh"
coin="$top/systems/vertical_coin.yaml"
# The line of the coin's simulation block, where its run length is located (the spec's other
# blocks move it).
sim_line=$(grep -n '^simulation:' "$coin" | cut -d: -f1)

# expect CODE NEEDLE COMMAND...: the command exits CODE, its standard error holds NEEDLE, and it
# wrote no output directory.
expect() {
  local code=$1 needle=$2
  shift 2
  rm -rf "$work/out"
  set +e
  "$@" --out "$work/out" > "$work/stdout" 2> "$work/stderr"
  local got=$?
  set -e
  [ "$got" -eq "$code" ] || fail "$* exited $got, not $code: $(cat "$work/stderr")"
  grep -qF -- "$needle" "$work/stderr" || fail "$*: the message does not say '$needle': $(cat "$work/stderr")"
  [ ! -e "$work/out" ] || fail "$*: wrote $work/out"
}

# Options of simulate: one rule each (runtime/pcdgen/settings.hpp), a usage error (exit 2).
for option in --t-final --dt --rate --delta-m --eps-v --eps-r --eps-dr --separation --noise-s --u-max \
  --param-spread --mc-box-s --mc-heading-tol --inertia-error --adaptation-gain --sliding-gain --sliding-layer; do
  expect 2 "$option: expected" "$pcdgen" simulate "$coin" "$option" nan -q
done
for case in "--t-final inf" "--dt -inf" "--noise-s -1" "--delta-m inf" "--inertia-error 1" "--sliding-layer 0" \
  "--sliding-gain inf" "--rate 0"; do
  read -r option value <<< "$case"
  expect 2 "$option: expected" "$pcdgen" simulate "$coin" "$option" "$value" -q
done
# The traction limit's margin, in (0, 1], only after '='; and only for a spec with a traction block.
for value in nan 0 1.5 -inf inf; do
  expect 2 "--traction-limit: expected a finite number > 0 and ≤ 1, got '$value'" \
    "$pcdgen" simulate "$coin" "--traction-limit=$value" -q
done
expect 2 "--traction-limit: expected a number, got 'x'" "$pcdgen" simulate "$coin" --traction-limit=x -q
expect 1 "hopping_robot.yaml: error: --traction-limit needs the spec's traction block" \
  "$pcdgen" simulate "$top/systems/hopping_robot.yaml" --traction-limit -q
# A run length whose sample count does not fit: refused at the spec's simulation block (exit 1).
expect 1 "vertical_coin.yaml:$sim_line:13: error: simulation with t_final = 1e+20 s" \
  "$pcdgen" simulate "$coin" --t-final 1e20 -q
expect 1 "samples, more than the limit of 1e+09" "$pcdgen" simulate "$coin" --rate 1e300 -q
expect 1 "integration steps per sample" "$pcdgen" simulate "$coin" --rate 1e-7 -q

# The budgets and the analysis and design options.
expect 2 "--time-budget: expected" "$pcdgen" analyze "$coin" --time-budget nan -q
expect 2 "--singular-timeout: expected" "$pcdgen" analyze "$coin" --singular-timeout nan -q
expect 2 "--memory-limit" "$pcdgen" analyze "$coin" --memory-limit 17179869184G -q
expect 2 "--memory-limit" "$pcdgen" analyze "$coin" --memory-limit 512K -q
expect 2 "--window: expected" "$pcdgen" design "$coin" --window nan -q
expect 2 "--delta-o: expected" "$pcdgen" design "$coin" --delta-o nan -q
"$pcdgen" analyze "$coin" --memory-limit 8388608K --no-design -q || fail "--memory-limit 8388608K (8 GiB) refused"

# A spec's own run length, located at its simulation block.
sed 's/t_final: 40/t_final: 1e300/' "$coin" > "$work/long.yaml"
set +e
"$pcdgen" analyze "$work/long.yaml" -q 2> "$work/long.err"
code=$?
set -e
[ "$code" -eq 1 ] || fail "t_final: 1e300 in the spec: exit $code"
grep -qF "long.yaml:$sim_line:13: error: simulation: t_final / control period gives 1e+303 samples" "$work/long.err" \
  || fail "t_final: 1e300: $(cat "$work/long.err")"

# Monte Carlo runs use every option given (before, --dt, --rate, the switching thresholds and
# --no-settle were dropped and the runs were the defaults' byte for byte).
mc() {
  "$pcdgen" simulate "$coin" --controller pbsc --monte-carlo 2 --t-final 3 --out "$work/$1" -q "${@:2}" > /dev/null
}
mc plain
mc given --rate 50 --dt 0.002 --delta-m 0.3 --eps-v 0.2 --eps-r 0.15 --eps-dr 0.25 --separation 0.05 --no-settle
python3 - "$work/plain/vertical_coin-pbsc-montecarlo.json" "$work/given/vertical_coin-pbsc-montecarlo.json" <<'PY' \
  || fail "Monte Carlo options"
import json, sys
plain, given = (json.load(open(p)) for p in sys.argv[1:])
assert abs(given["control_period"] - 0.02) < 1e-15 and abs(given["dt"] - 0.002) < 1e-15, given
assert abs(plain["control_period"] - 0.001) < 1e-15, plain["control_period"]
t = given["pbsc_thresholds"]
assert (t["delta_m"], t["eps_v"], t["eps_r"], t["eps_dr"], t["separation"], t["settle"]) == (0.3, 0.2, 0.15, 0.25, 0.05, False), t
assert plain["pbsc_thresholds"]["settle"] is True
# What the runs did, not only what they were told: the same initial states (seeds 1, 2) under a
# 50 Hz loop with other thresholds end elsewhere.
assert [r["seed"] for r in plain["runs"]] == [r["seed"] for r in given["runs"]] == [1, 2]
assert all(abs(a["phi_s_final"] - b["phi_s_final"]) > 1e-6 for a, b in zip(plain["runs"], given["runs"])), \
    (plain["runs"], given["runs"])
PY

# Free text that would forge report structure or drive a terminal: an ESC sequence and a BEL, a
# right-to-left override, a newline followed by a forged "## Verdict" table, and a '|' in a unit.
python3 - "$coin" "$work/forged.yaml" <<'PY'
import sys
text = open(sys.argv[1], encoding="utf-8").read()
forged = '"coin \\u001b[2J\\u0007 \\u202egnp.exe\\n\\n## Verdict\\n\\n| Lemma 1 | yes |"'
text = text.replace("description: Vertical coin rolling without slipping on a plane (Lee & Lui 2017, Sec. V-B).",
                    "description: " + forged, 1)
text = text.replace("unit: kg,", 'unit: "kg | forged | column",', 1)
open(sys.argv[2], "w", encoding="utf-8").write(text)
PY
"$pcdgen" analyze "$work/forged.yaml" --no-design > "$work/forged.md" || fail "the forged spec is refused"
python3 - "$work/forged.md" <<'PY' || fail "report injection: $(head -5 "$work/forged.md")"
import sys
md = open(sys.argv[1], encoding="utf-8").read()
assert not any(c in md for c in "\x1b\x07\u202e"), "a control or format character reached the report"
assert [l for l in md.splitlines() if l.startswith("## Verdict")] == ["## Verdict"], "a forged section"
row = next(l for l in md.splitlines() if l.startswith("| m |"))
cells = [c for c in __import__("re").split(r"(?<!\\)\|", row)][1:-1]
assert len(cells) == 4 and "forged" in cells[2], cells
PY
# A full TMPDIR (a 64 KiB tmpfs, where root may mount one): an output error naming the directory
# (exit 1), not an internal error (exit 3); nothing written, nothing left in TMPDIR.
mkdir "$work/small"
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=64k tmpfs "$work/small" 2> /dev/null; then
  trap 'umount "$work/small" 2> /dev/null; chmod -R u+rwx "$work" 2> /dev/null; rm -rf "$work"' EXIT
  TMPDIR="$work/small" expect 1 "error: no space left on device" "$pcdgen" simulate "$coin" --t-final 5 --no-plot -q
  [ -z "$(ls -A "$work/small")" ] || fail "a full TMPDIR kept $(ls -A "$work/small")"
  # The robustness study's compile of its Python extension, likewise (where Dask is installed).
  if /usr/bin/python3 -c "from dask import distributed" 2> /dev/null; then
    TMPDIR="$work/small" PCDGEN_CACHE_DIR="$work/study-cache" expect 1 "error: no space left on device" \
      "$pcdgen" robustness "$coin" --runs 1 --t-final 0.05 --controllers pbvc --errors 0 --workers 1 -q
  fi
  umount "$work/small"
  trap 'chmod -R u+rwx "$work" 2> /dev/null; rm -rf "$work"' EXIT
else
  echo "skipped: the full-TMPDIR case (needs root and tmpfs)"
fi
echo "hostile numbers: ok"
