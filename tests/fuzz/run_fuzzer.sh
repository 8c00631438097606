#!/usr/bin/env bash
# Runs both libFuzzer targets of tests/fuzz side by side for SECONDS (default 60) each, from a
# fixed seed, on the seed corpus: systems/, the bad-input specs, the analysis specs (spec target)
# and expression_seeds/ (expression target). Any crash, undocumented exception, unlocated error,
# timeout (> 20 s for one input) or out-of-memory (> 4 GB) is a finding: its input is kept in
# BUILD/fuzz-findings/ and the script exits 1. Turn each finding into a spec in
# tests/fuzz/findings/ (docs/testing.md).
#
#   tests/fuzz/run_fuzzer.sh BUILD SOURCE_DIR [SECONDS]
# BUILD must be configured with -DPCDGEN_FUZZ=ON (clang), e.g. build-san of .ci/run.
set -euo pipefail
build=$1 source=$2 seconds=${3:-60}
findings=$build/fuzz-findings
work=$(mktemp -d "${TMPDIR:-/tmp}/pcdgen_fuzz_XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$findings"
export LSAN_OPTIONS="suppressions=$source/tests/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"

run() {  # name seeds...
  local name=$1
  shift
  mkdir -p "$work/$name"
  # The first directory is the working corpus (libFuzzer adds to it); the seeds are only read.
  "$build/tests/fuzz/pcdgen_${name}_fuzzer" -seed=1 -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 \
    -max_len=8192 -dict="$source/tests/fuzz/spec.dict" -print_final_stats=1 \
    -artifact_prefix="$findings/$name-" "$work/$name" "$@" >"$work/$name.log" 2>&1
}

status=0
run spec "$source/systems" "$source/tests/bad_input/specs" "$source/tests/analysis/specs/claims" \
  "$source/tests/analysis/specs/new_systems" &
spec_pid=$!
run expression "$source/tests/fuzz/expression_seeds" &
expression_pid=$!
for target in spec:$spec_pid expression:$expression_pid; do
  name=${target%%:*}
  if wait "${target#*:}"; then
    echo "fuzz $name: no finding in ${seconds} s ($(grep -ao 'stat::number_of_executed_units: *[0-9]*' \
      "$work/$name.log" | grep -o '[0-9]*$') inputs)"
  else
    status=1
    echo "fuzz $name: FINDING (log tail below; inputs in $findings)"
    tail -n 40 "$work/$name.log"
  fi
done
exit $status
