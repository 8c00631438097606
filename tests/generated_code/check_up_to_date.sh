#!/usr/bin/env bash
# generated/ must be byte-identical to what the current generator emits for systems/.
set -euo pipefail
pcdgen=$1
top=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for spec in "$top"/systems/*.yaml; do
  "$pcdgen" generate "$spec" -o "$out" --quiet
done
if ! diff -r "$top/generated" "$out" > "$out.diff" 2>&1; then
  head -40 "$out.diff"
  echo
  echo "generated/ is out of date with systems/, templates/ or the generator."
  echo "Regenerate it with:  make regenerate   (then commit generated/)"
  rm -f "$out.diff"
  exit 1
fi
rm -f "$out.diff"
# Determinism: a second generation gives the same bytes.
out2=$(mktemp -d)
for spec in "$top"/systems/*.yaml; do "$pcdgen" generate "$spec" -o "$out2" --quiet; done
diff -r "$out" "$out2" > /dev/null || { echo "generation is not deterministic"; rm -rf "$out2"; exit 1; }
rm -rf "$out2"
echo "generated/ is up to date ($(ls "$top/generated" | wc -l) systems)"
