#!/bin/sh
# A stand-in for $CXX in the simulator-cache tests. It compiles each distinct cache entry for real
# once (with c++), keeps the binary as $PCDGEN_TEST_PREBUILT/<entry name> (the name holds pcdgen's
# cache key, so any change of sources, runtime or compiler compiles afresh), and afterwards
# "compiles" that entry by copying the kept binary. Tests can then rebuild entries many times in
# seconds. Every compile is appended to $PCDGEN_TEST_COMPILES if set, and waits
# $PCDGEN_TEST_COMPILE_DELAY seconds if set (to hold a cold build open for concurrent runs). With
# $PCDGEN_TEST_COMPILE_HOLD (files, space-separated) it waits instead until one of those files
# says a run is waiting for the lock, at most 120 s: a fixed delay loses that race on a loaded
# machine, when the other run's analysis takes longer than the delay.
set -eu
out=""
prev=""
for a in "$@"; do
  [ "$prev" = "-o" ] && out=$a
  prev=$a
done
[ -n "$out" ] || exec c++ "$@"  # --version, for pcdgen's cache key
[ -z "${PCDGEN_TEST_COMPILES:-}" ] || echo "$out" >> "$PCDGEN_TEST_COMPILES"
[ -z "${PCDGEN_TEST_COMPILE_DELAY:-}" ] || sleep "$PCDGEN_TEST_COMPILE_DELAY"
if [ -n "${PCDGEN_TEST_COMPILE_HOLD:-}" ]; then
  tries=0
  # shellcheck disable=SC2086  # the list is meant to split
  until grep -qs "waiting for another pcdgen" $PCDGEN_TEST_COMPILE_HOLD || [ "$tries" -ge 600 ]; do
    sleep 0.2
    tries=$((tries + 1))
  done
fi
keep="$PCDGEN_TEST_PREBUILT/$(basename "$(dirname "$out")")"
if [ -f "$keep" ]; then
  cp "$keep" "$out"
  exit 0
fi
c++ "$@"
mkdir -p "$PCDGEN_TEST_PREBUILT"
cp "$out" "$keep.$$"
mv "$keep.$$" "$keep"
