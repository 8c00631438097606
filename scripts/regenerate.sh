#!/usr/bin/env bash
# Rewrites generated/ from systems/*.yaml with the given pcdgen binary (run from any directory).
set -euo pipefail
pcdgen=$1
top=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for spec in "$top"/systems/*.yaml; do
  "$pcdgen" generate "$spec" -o "$out" --quiet
done
rm -rf "$top/generated"
mkdir -p "$top/generated"
cp -r "$out"/. "$top/generated/"
echo "regenerated $(ls "$top/generated" | wc -l) systems into generated/"
