#!/usr/bin/env bash
# `pcdgen robustness` run from a directory holding a planted dask.py, numpy.py and pcdgen/ package:
# none of them may run (python -m / -c would put the working directory first on sys.path; the
# command sets PYTHONSAFEPATH). Usage: robustness_shadowing_test.sh PCDGEN
set -euo pipefail
pcdgen=$(realpath "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
plant='open(__import__("os").path.join(__import__("os").path.dirname(__file__), "PWNED"), "w").write("ran")'
mkdir -p "$work/cwd/pcdgen"
for f in dask.py numpy.py pybind11.py pcdgen/__init__.py; do echo "$plant" > "$work/cwd/$f"; done
# Sensitivity: an interpreter that does not leave the working directory out runs the plant.
(cd "$work/cwd" && env -u PYTHONSAFEPATH python3 -c "import numpy" 2> /dev/null || true)
[ -e "$work/cwd/PWNED" ] || { echo "FAIL: the planted numpy.py did not run without PYTHONSAFEPATH: the test is vacuous"; exit 1; }
rm -f "$work/cwd/PWNED" "$work/cwd/pcdgen/PWNED"
code=0
(cd "$work/cwd" && env -u PYTHONSAFEPATH "$pcdgen" robustness --help > "$work/help.txt" 2>&1) || code=$?
[ "$code" -eq 0 ] || { echo "FAIL: pcdgen robustness --help exit $code: $(cat "$work/help.txt")"; exit 1; }
grep -q "usage: pcdgen robustness" "$work/help.txt" || { echo "FAIL: not the study's help: $(cat "$work/help.txt")"; exit 1; }
if [ -e "$work/cwd/PWNED" ] || [ -e "$work/cwd/pcdgen/PWNED" ]; then
  echo "FAIL: a module planted in the working directory ran"
  exit 1
fi
echo "robustness shadowing: ok"
