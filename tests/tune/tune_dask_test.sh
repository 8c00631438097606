#!/usr/bin/env bash
# `pcdgen tune --dask` (docs/tuning.md, "On Dask"): the rollouts on a private LocalCluster of 1 and
# of 2 workers give the fragment, report and log of the local search byte for byte; run from a
# directory with planted Python modules none of them runs; and a scheduler address that is not
# one is refused before anything runs, with no fragment.
set -euo pipefail
source "$(dirname "$0")/../cli/common.sh"
spec=$top/tests/tune/specs/vertical_coin_hand_chosen.yaml
common=(--controller pbvc --evaluations 5 --runs 4 --validation-runs 4 --t-final 12 --free ks,kp --seed 2 -q)

run() {  # name options...
  local name=$1
  shift
  mkdir "$work/$name"
  "$pcdgen" tune "$spec" "${common[@]}" "$@" --fragment "$work/$name/f.yaml" --report "$work/$name/r.md" \
    --log "$work/$name/l.json" > /dev/null 2> "$work/$name.err" || fail "tune $*: $(cat "$work/$name.err")"
}
run local --workers 1
run dask1 --dask --workers 1
run dask2 --dask --workers 2
for d in dask1 dask2; do
  for f in f.yaml r.md l.json; do
    cmp -s "$work/local/$f" "$work/$d/$f" || fail "$f differs between the local search and $d"
  done
done

# Run from a directory holding a planted dask.py and pcdgen/ package (robustness_shadowing's test
# for this command): neither may run in the helper or its workers, and the result is the same.
plant='open(__import__("os").path.join(__import__("os").path.dirname(__file__), "PWNED"), "w").write("ran")'
mkdir -p "$work/cwd/pcdgen"
for f in dask.py distributed.py pcdgen/__init__.py; do echo "$plant" > "$work/cwd/$f"; done
exe=$(realpath "$pcdgen")
(cd "$work/cwd" && env -u PYTHONSAFEPATH "$exe" tune "$spec" "${common[@]}" --dask --workers 1 \
  --fragment "$work/shadow.yaml" > /dev/null 2> "$work/shadow.err") || fail "tune from a planted directory: $(cat "$work/shadow.err")"
[ ! -e "$work/cwd/PWNED" ] && [ ! -e "$work/cwd/pcdgen/PWNED" ] || fail "a module planted in the working directory ran"
cmp -s "$work/local/f.yaml" "$work/shadow.yaml" || fail "the fragment differs when run from the planted directory"

refused() {  # message options...
  local message=$1
  shift
  rm -f "$work/bad.yaml"
  set +e
  "$pcdgen" tune "$spec" "${common[@]}" "$@" --fragment "$work/bad.yaml" > /dev/null 2> "$work/bad.txt"
  local got=$?
  set -e
  [ "$got" -eq 1 ] || fail "tune $*: exit $got, expected 1 ($(cat "$work/bad.txt"))"
  grep -qF -- "$message" "$work/bad.txt" || fail "tune $*: message lacks '$message': $(cat "$work/bad.txt")"
  [ ! -e "$work/bad.yaml" ] || fail "tune $*: a fragment was written"
}
refused "not a Dask scheduler address" --scheduler 'inproc://x'
refused "not a Dask scheduler address" --scheduler 'tcp://host:0'
refused "cannot connect" --scheduler 'tcp://127.0.0.1:9'
refused "has its own workers" --scheduler 'tcp://127.0.0.1:9' --workers 1
echo "tune_dask: ok"
