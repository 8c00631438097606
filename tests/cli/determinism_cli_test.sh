#!/usr/bin/env bash
# Determinism across processes: pcdgen run in separate processes with address-space randomisation
# on (as any program runs; pcdgen no longer turns it off), and once with it off (setarch -R), must
# write the same bytes every time: reports, design and generated code.
set -euo pipefail
source "$(dirname "$0")/common.sh"

[ "$(cat /proc/sys/kernel/randomize_va_space 2>/dev/null || echo 0)" != 0 ] ||
  echo "note: the kernel has ASLR off; the runs differ only in what setarch changes"

specs="systems/hopping_robot.yaml systems/wmr_experiment3.yaml tests/analysis/specs/new_systems/radial_row_2d.yaml"
run() {  # run DIR [prefix...]
  local dir=$1
  shift
  mkdir -p "$dir"
  for spec in $specs; do
    local n
    n=$(basename "$spec" .yaml)
    "$@" "$pcdgen" analyze "$top/$spec" --json "$dir/$n.json" --markdown "$dir/$n.md" > /dev/null
    if grep -q "^control:" "$top/$spec"; then
      "$@" "$pcdgen" generate "$top/$spec" -o "$dir/gen" -q
      "$@" "$pcdgen" design "$top/$spec" --starts 2 --json "$dir/$n.design.json" --markdown "$dir/$n.design.md" > /dev/null
    fi
  done
}

run "$work/1"
for k in 2 3; do
  run "$work/$k"
  diff -r "$work/1" "$work/$k" > "$work/diff.txt" || fail "runs 1 and $k differ: $(head -20 "$work/diff.txt")"
done
if setarch "$(uname -m)" -R true 2> /dev/null; then
  run "$work/R" setarch "$(uname -m)" -R
  diff -r "$work/1" "$work/R" > "$work/diff.txt" || fail "the run without ASLR differs: $(head -20 "$work/diff.txt")"
else
  echo "note: setarch -R refused here (no personality(2)); compared ASLR runs only"
fi
[ "$(find "$work/1" -type f | wc -l)" -ge 10 ] || fail "too few outputs compared: $(find "$work/1" -type f)"
echo "determinism: $(find "$work/1" -type f | wc -l) files identical over 3 ASLR runs and one without"
