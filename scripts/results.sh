#!/usr/bin/env bash
# `make results`: every paper scenario with both controllers, the emulated experiment's Monte
# Carlo study, the plots (docs/results/*.png) and the table in docs/results.md, from the spec
# files alone. Usage: scripts/results.sh PCDGEN_BINARY
set -euo pipefail
pcdgen=$1
top=$(cd "$(dirname "$0")/.." && pwd)
out="$top/out/results"
mkdir -p "$out" "$top/docs/results"
for system in hopping_robot vertical_coin wmr_formation4 wmr_experiment3; do
  for controller in pbvc pbsc; do
    "$pcdgen" simulate "$top/systems/$system.yaml" --controller "$controller" --out "$out" --quiet
    cp "$out/$system-$controller.png" "$top/docs/results/"
  done
done
runs=${MONTE_CARLO_RUNS:-100}
# Monte Carlo over initial states, plant parameter error (0 to 30 %) and noise seeds.
for spread in 0 10 20 30; do
  for controller in pbvc pbsc; do
    "$pcdgen" simulate "$top/systems/wmr_experiment3.yaml" --controller "$controller" --monte-carlo "$runs" \
      --param-spread "$(awk -v p="$spread" 'BEGIN { printf "%.2f", p / 100 }')" --mc-position-tol 0.02 \
      --out "$out/mc-$spread" --quiet
  done
done
# Theorem 4 by design: the Ipopt design of every system, and the coin's PBSC with its designed set.
for system in hopping_robot vertical_coin wmr wmr_formation4 wmr_experiment3; do
  "$pcdgen" design "$top/systems/$system.yaml" --json "$out/$system-design.json" --fragment "$out/$system-design.yaml" -q
done
# The committed coin already has design's set: its PBSC is the row above; beside it the same spec
# with the paper's set θ ∈ {0, π/2, π} (same gains, thresholds, initial state and traction limit).
paper_set="$out/vertical_coin_paper_set.yaml"
sed 's/^    switching: \[.*\]$/    switching: [{theta: 0}, {theta: pi\/2}, {theta: pi}]/' "$top/systems/vertical_coin.yaml" > "$paper_set"
grep -q '^    switching: \[{theta: 0}, {theta: pi/2}, {theta: pi}\]$' "$paper_set" ||
  { echo "results: the coin spec's switching line was not found" >&2; exit 1; }
mkdir -p "$out/paper_set"
"$pcdgen" simulate "$paper_set" --controller pbsc --out "$out/paper_set" --quiet
cp "$out/paper_set/vertical_coin-pbsc.png" "$top/docs/results/vertical_coin-pbsc-paper-set.png"
python3 "$top/scripts/results_table.py" "$out" "$top/docs/results.md"
echo "results: wrote docs/results.md and docs/results/*.png (CSV and JSON in out/results/)"
