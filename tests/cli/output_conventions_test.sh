#!/usr/bin/env bash
# The output conventions every command shares (docs/cli.md, "Output files"): the spec stamp is
# sha256sum's digest of the spec (reports and generated header); `analyze` and
# `design` make the folders their files need, as `simulate` makes --out, only when the files are
# written (never on an error, never through a file); `-` is standard output for every file
# option and carries that document alone; a directory option refuses `-` as a usage error.
set -uo pipefail
source "$(dirname "$0")/common.sh"
spec="$top/systems/vertical_coin.yaml"
analyze() { "$pcdgen" analyze "$spec" --no-design "$@"; }

analyze --json "$work/ref.json" --markdown "$work/ref.md" || fail "reference run failed"

# One identity: the stamp of the reports and of the generated header is the SHA-256 of the spec
# file as sha256sum computes it.
digest=$(sha256sum < "$spec" | cut -d' ' -f1)
python3 -c 'import json,sys; sys.exit(json.load(open(sys.argv[1]))["spec"]["hash"] != sys.argv[2])' "$work/ref.json" "$digest" ||
  fail "the JSON report's spec.hash is not sha256sum's $digest"
grep -q "(hash \`$digest\`)" "$work/ref.md" || fail "the Markdown report's stamp is not sha256sum's $digest"
"$pcdgen" generate "$spec" -o "$work/gen" -q || fail "generate"
grep -q "(spec hash $digest)" "$work/gen/vertical_coin/vertical_coin.hpp" || fail "the header's stamp is not sha256sum's"
grep -q "spec_hash = \"$digest\";" "$work/gen/vertical_coin/vertical_coin.hpp" || fail "Model::spec_hash is not sha256sum's"

# Missing folders are made, for each output, and the reports are the reference's.
analyze --json "$work/new/a/b/r.json" --markdown "$work/new/c/r.md" || fail "analyze into new folders failed"
cmp -s "$work/new/a/b/r.json" "$work/ref.json" || fail "the JSON in a new folder differs"
cmp -s "$work/new/c/r.md" "$work/ref.md" || fail "the Markdown in a new folder differs"
# A relative path below the working directory, as a user types it.
(cd "$work" && analyze --json reports/2026/r.json -q) || fail "relative new folder"
cmp -s "$work/reports/2026/r.json" "$work/ref.json" || fail "the JSON in a relative new folder differs"

# A spec error: exit 1 and no folder made.
printf 'system: broken\ncoordinates: {s: [x], r: [\n' > "$work/broken.yaml"
"$pcdgen" analyze "$work/broken.yaml" --json "$work/never/r.json" 2> "$work/err"
[ $? -eq 1 ] || fail "broken spec: exit not 1: $(cat "$work/err")"
[ ! -e "$work/never" ] || fail "a folder was made for a spec that failed"

# A path through a regular file is refused before the analysis, and nothing is made.
echo file > "$work/plain"
"$pcdgen" analyze "$spec" --no-design --json "$work/plain/sub/r.json" 2> "$work/err"
[ $? -eq 1 ] && grep -q "$work/plain/sub/r.json: error: $work/plain is not a directory" "$work/err" ||
  fail "path through a file: $(cat "$work/err")"
[ "$(cat "$work/plain")" = file ] || fail "the file on the way was changed"
# The same file twice in a folder that does not exist yet: refused, the folder not made.
"$pcdgen" analyze "$spec" --no-design --json "$work/twice/a.json" --markdown "$work/twice/./x/../a.json" 2> "$work/err"
[ $? -eq 1 ] && grep -q "is the same file as" "$work/err" || fail "same file in a new folder: $(cat "$work/err")"
[ ! -e "$work/twice" ] || fail "a folder was made although the outputs were refused"

# design makes its folders too (the coin's design is quick).
"$pcdgen" design "$spec" --json "$work/d/new/d.json" --fragment "$work/d/new/f.yaml" -q || fail "design into new folders"
[ -s "$work/d/new/d.json" ] && [ -s "$work/d/new/f.yaml" ] || fail "design wrote nothing into the new folder"

# `-` is standard output for every file option, with the same bytes as the file.
analyze --json - > "$work/stdout.json" || fail "analyze --json -"
cmp -s "$work/stdout.json" "$work/ref.json" || fail "analyze --json - differs from the file"
analyze --markdown - > "$work/stdout.md" || fail "analyze --markdown -"
cmp -s "$work/stdout.md" "$work/ref.md" || fail "analyze --markdown - differs from the file"
analyze --json "$work/side.json" --markdown - > "$work/stdout2.md" || fail "analyze --markdown - with --json"
cmp -s "$work/stdout2.md" "$work/ref.md" || fail "with --json F --markdown -, standard output is not the Markdown alone"
"$pcdgen" design "$spec" --json "$work/dref.json" --markdown "$work/dref.md" --fragment "$work/dref.yaml" \
  --write-spec "$work/dref-spec.yaml" -q || fail "design reference"
for option in json markdown fragment write-spec; do
  case $option in
    json) ref=$work/dref.json ;;
    markdown) ref=$work/dref.md ;;
    fragment) ref=$work/dref.yaml ;;
    write-spec) ref=$work/dref-spec.yaml ;;
  esac
  "$pcdgen" design "$spec" "--$option" - -q > "$work/design.out" 2> "$work/err" || fail "design --$option -: $(cat "$work/err")"
  cmp -s "$work/design.out" "$ref" || fail "design --$option - differs from the file"
done

# A directory option cannot be standard output: a usage error, and no folder named -.
(
  cd "$work" || exit 1
  "$pcdgen" generate "$spec" -o - 2> "$work/err"
  [ $? -eq 2 ] && grep -q "cannot be a directory" "$work/err" || fail "generate -o -: $(cat "$work/err")"
  "$pcdgen" simulate "$spec" --out - 2> "$work/err"
  [ $? -eq 2 ] && grep -q "cannot be a directory" "$work/err" || fail "simulate --out -: $(cat "$work/err")"
  if python3 -c 'import distributed' 2> /dev/null; then
    "$pcdgen" robustness "$spec" --out - 2> "$work/err"
    [ $? -eq 2 ] && grep -q "cannot be a directory" "$work/err" || fail "robustness --out -: $(cat "$work/err")"
  fi
  [ ! -e "$work/-" ] || fail "a folder named - was made"
) || exit 1
echo "output conventions: all checks passed"
