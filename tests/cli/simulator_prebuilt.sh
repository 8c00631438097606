#!/usr/bin/env bash
# ctest fixture: compiles the vertical coin's simulator once (through tests/cli/copying_cxx.sh),
# so the cache and hostile-path tests can build and rebuild cache entries by copying it.
set -euo pipefail
source "$(dirname "$0")/common.sh"
export PCDGEN_TEST_PREBUILT=$3
export PCDGEN_CACHE_DIR="$work/cache" CXX="$top/tests/cli/copying_cxx.sh"
"$pcdgen" simulate "$top/systems/vertical_coin.yaml" --t-final 0.1 --no-plot -q --out "$work/out" > /dev/null
ls "$PCDGEN_TEST_PREBUILT"/vertical_coin-* > /dev/null
