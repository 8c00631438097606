#!/usr/bin/env bash
# `pcdgen simulate --out DIR` with hostile directory names: quotes, newlines,
# gnuplot's `system "…"`, backquotes, `$(…)`, spaces, a leading '-', gnuplot's "<command" and
# "|command" file names, non-ASCII. Each run must write the CSV, the JSON and a non-empty PNG, and
# no embedded command may run (no PWNED file anywhere). When gnuplot fails, standard output must
# not claim a PNG.
set -euo pipefail
source "$(dirname "$0")/common.sh"
export PCDGEN_TEST_PREBUILT=$3
mkdir "$work/tmp" "$work/cwd"
export TMPDIR="$work/tmp" CXX="$top/tests/cli/copying_cxx.sh" PCDGEN_CACHE_DIR="$work/cache"
spec="$top/systems/vertical_coin.yaml"
command -v gnuplot > /dev/null || { echo "gnuplot is not installed: skipped"; exit 0; }

names=("o'brien" "q'
system \"touch PWNED\"
'" "\`touch PWNED\`" "\$(touch PWNED)" "with space" "-lead" "<touch PWNED #" "|touch PWNED #" "ünïcødé-路径")
cd "$work/cwd"  # relative names; a command that ran would leave PWNED here or in a parent
dirs=("${names[@]}" "$work/abs/${names[1]}")  # each name relative, and one absolute
for dir in "${dirs[@]}"; do
  "$pcdgen" simulate "$spec" --t-final 0.5 --out="$dir" -q > "$work/run.out" 2> "$work/run.err" ||
    fail "--out '$dir': exit $?: $(cat "$work/run.err")"
  for ext in csv json png; do
    [ -s "$dir/vertical_coin-pbvc.$ext" ] || fail "--out '$dir': no $ext"
  done
  grep -Fq "vertical_coin-pbvc.png" "$work/run.out" || fail "--out '$dir': PNG not reported"
  [ ! -s "$work/run.err" ] || fail "--out '$dir': unexpected messages: $(cat "$work/run.err")"
done
[ -z "$(find "$work" -name PWNED)" ] || fail "a command embedded in a directory name ran"
[ -z "$(ls -A "$work/tmp")" ] || fail "temporary files left: $(ls -A "$work/tmp")"

# A gnuplot that fails, and one that "succeeds" without drawing: a warning, exit 0, the CSV and
# JSON written, and standard output does not claim the PNG.
mkdir "$work/bin"
printf '#!/bin/sh\necho "gnuplot: broken" >&2\nexit 1\n' > "$work/bin/gnuplot"
chmod +x "$work/bin/gnuplot"
PATH="$work/bin:$PATH" "$pcdgen" simulate "$spec" --t-final 0.5 --out "o'brien" -q > "$work/f.out" 2> "$work/f.err"
grep -q "warning: no plot: gnuplot failed (exit 1): gnuplot: broken" "$work/f.err" ||
  fail "gnuplot failure not reported: $(cat "$work/f.err")"
grep -q "the existing o'brien/vertical_coin-pbvc.png is from an earlier run" "$work/f.err" ||
  fail "stale PNG not pointed out: $(cat "$work/f.err")"
grep -q "^wrote o'brien/vertical_coin-pbvc.csv, o'brien/vertical_coin-pbvc.schema.json, o'brien/vertical_coin-pbvc.json$" "$work/f.out" ||
  fail "stdout after a gnuplot failure: $(cat "$work/f.out")"
printf '#!/bin/sh\nexit 0\n' > "$work/bin/gnuplot"
PATH="$work/bin:$PATH" "$pcdgen" simulate "$spec" --t-final 0.5 --out "$work/n" -q > "$work/n.out" 2> "$work/n.err"
grep -q "warning: no plot: gnuplot wrote no image" "$work/n.err" || fail "missing PNG not reported: $(cat "$work/n.err")"
grep -q "png" "$work/n.out" && fail "stdout claims a PNG gnuplot did not write: $(cat "$work/n.out")"
[ ! -e "$work/n/vertical_coin-pbvc.png" ] || fail "a PNG appeared"
[ -s "$work/n/vertical_coin-pbvc.csv" ] || fail "no CSV without a plot"
# --out naming a file, or nothing: refused, the file untouched.
echo keep > "$work/file"
set +e
"$pcdgen" simulate "$spec" --t-final 0.5 --out "$work/file" -q > /dev/null 2> "$work/file.err"
code=$?
"$pcdgen" simulate "$spec" --out '' -q > /dev/null 2> "$work/empty.err"
empty=$?
set -e
[ "$code" -eq 1 ] && grep -q "exists and is not a directory" "$work/file.err" || fail "--out FILE: $code $(cat "$work/file.err")"
[ "$(cat "$work/file")" = keep ] || fail "--out FILE changed the file"
[ "$empty" -eq 2 ] || fail "--out '': exit $empty"
echo "simulate with hostile output paths: all checks passed"
