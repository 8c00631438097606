#!/usr/bin/env bash
# The C++ sources we write follow .clang-format (docs/testing.md). Emitted code (generated/ and
# the golden files of tests/emit) is the generator's output and is left as emitted.
#   bash scripts/check_format.sh          # exit 1 and clang-format's complaints if any file differs
#   bash scripts/check_format.sh --fix    # format them in place
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files -- 'generator/*.cpp' 'generator/*.hpp' 'runtime/*.hpp' 'tests/*.cpp' 'tests/*.hpp' \
  'bench/*.cpp' 'bench/*.hpp' 'examples/*.cpp' ':!:tests/emit/golden/*')
if [[ ${1:-} == --fix ]]; then
  clang-format -i "${files[@]}"
else
  clang-format --dry-run -Werror "${files[@]}"
fi
