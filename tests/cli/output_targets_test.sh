#!/usr/bin/env bash
# Output targets through the real command line (docs/cli.md, "Output files"): devices and FIFOs
# written in place and never replaced, symbolic links followed and kept, hard links refused, a
# pair of outputs checked whole before either is touched, empty names refused, located errors
# with exit 1, and no temporary left behind on success or failure.
set -uo pipefail
source "$(dirname "$0")/common.sh"
chmod 755 "$work"
spec="$top/systems/vertical_coin.yaml"
# As root a broken pcdgen could replace the system's /dev/null: use private nodes of the same
# devices (null: 1,3; full: 1,7) then, and /dev/fd/1 (in /proc, which cannot be replaced) for
# /dev/stdout.
null=/dev/null full=/dev/full stdout=/dev/stdout
if [ "$(id -u)" = 0 ] && mknod "$work/null" c 1 3 2> /dev/null && mknod "$work/full" c 1 7; then
  null=$work/null full=$work/full stdout=/dev/fd/1
fi
analyze() { "$pcdgen" analyze "$spec" --no-design "$@"; }
# Runs a command that must fail with exit 1 and a located message "PATH: error: ..." on stderr.
expect_output_error() {
  local path=$1 pattern=$2
  shift 2
  "$@" > "$work/stdout" 2> "$work/stderr"
  local code=$?
  [ "$code" -eq 1 ] || fail "exit $code (expected 1) for: $* -- $(cat "$work/stderr")"
  grep -qF -- "$path: error: " "$work/stderr" || fail "no located message for $path: $(cat "$work/stderr")"
  grep -q -- "$pattern" "$work/stderr" || fail "message lacks '$pattern': $(cat "$work/stderr")"
}
no_temporaries() {
  local left
  left=$(find "$@" -maxdepth 2 -name '.pcdgen-*' 2> /dev/null)
  [ -z "$left" ] || fail "temporaries left behind: $left"
}
fingerprint() { stat -c '%i %s %Y %a' "$1" && sha256sum < "$1"; }

# The reference reports, written to regular files.
analyze --json "$work/ref.json" --markdown "$work/ref.md" || fail "reference run failed"
[ -s "$work/ref.json" ] && [ -s "$work/ref.md" ] || fail "reference reports are empty"
no_temporaries "$work"

# A regular file is replaced, keeping its permissions.
echo old > "$work/kept.json"
chmod 640 "$work/kept.json"
analyze --json "$work/kept.json" -q || fail "rewrite of an existing file failed"
cmp -s "$work/kept.json" "$work/ref.json" || fail "rewritten file differs from the reference"
[ "$(stat -c %a "$work/kept.json")" = 640 ] || fail "mode not kept: $(stat -c %a "$work/kept.json")"

# /dev/null: written in place, still the character device, exit 0 (also when named twice).
analyze --json "$null" --markdown "$null" || fail "--json $null failed"
[ -c "$null" ] || fail "$null is no longer a character device"

# A FIFO: the reader gets the report; the FIFO stays a FIFO.
mkfifo "$work/pipe"
timeout 60 cat "$work/pipe" > "$work/from_pipe" &
reader=$!
timeout 60 "$pcdgen" analyze "$spec" --no-design --json "$work/pipe" -q || fail "writing to a FIFO failed"
wait "$reader"
[ -p "$work/pipe" ] || fail "the FIFO was replaced"
cmp -s "$work/from_pipe" "$work/ref.json" || fail "the FIFO's reader did not get the JSON report"

# /dev/stdout is the process's standard output: into a pipe, into a file, appended with >>.
analyze --json "$stdout" -q | cmp -s - "$work/ref.json" || fail "--json $stdout into a pipe"
analyze --json "$stdout" -q > "$work/stdout.json" || fail "--json $stdout into a file failed"
cmp -s "$work/stdout.json" "$work/ref.json" || fail "--json $stdout into a file"
echo first > "$work/log"
analyze --json "$stdout" -q >> "$work/log" || fail "--json $stdout >> log failed"
[ "$(head -1 "$work/log")" = first ] || fail ">> log: the earlier content was replaced"
tail -n +2 "$work/log" | cmp -s - "$work/ref.json" || fail ">> log: the report was not appended"

# - is standard output too, and then the Markdown report is not printed there as well; a file
# named - is ./-.
analyze --json - | cmp -s - "$work/ref.json" || fail "--json - is not the JSON report alone on stdout"
(cd "$work" && "$pcdgen" analyze "$spec" --no-design --json ./- -q) || fail "--json ./- failed"
cmp -s "$work/-" "$work/ref.json" || fail "--json ./- did not write the file named -"

# A symbolic link is followed: the target gets the report, the link stays (relative and dangling too).
mkdir "$work/real"
echo old > "$work/real/target.json"
ln -s real/target.json "$work/link.json"
analyze --json "$work/link.json" -q || fail "writing through a symbolic link failed"
[ -L "$work/link.json" ] || fail "the symbolic link was replaced"
[ "$(readlink "$work/link.json")" = real/target.json ] || fail "the symbolic link was changed"
cmp -s "$work/real/target.json" "$work/ref.json" || fail "the link's target did not get the report"
no_temporaries "$work" "$work/real"
ln -s real/new.json "$work/dangling.json"
analyze --json "$work/dangling.json" -q || fail "writing through a dangling link failed"
[ -L "$work/dangling.json" ] && cmp -s "$work/real/new.json" "$work/ref.json" || fail "dangling link: target not created"

# A hard link is refused (neither split nor written through), both names unchanged.
echo shared > "$work/a.json"
ln "$work/a.json" "$work/b.json"
before=$(fingerprint "$work/a.json")
expect_output_error "$work/a.json" "hard links" analyze --json "$work/a.json" -q
[ "$(fingerprint "$work/a.json")" = "$before" ] && [ "$(cat "$work/b.json")" = shared ] || fail "hard link touched"
[ "$(stat -c %h "$work/a.json")" = 2 ] || fail "hard link split"

# The pair is all or nothing: a directory as --markdown leaves the JSON as it was.
cp "$work/ref.json" "$work/pair.json"
touch -d '2001-01-01' "$work/pair.json"
echo stale >> "$work/pair.json"
touch -d '2001-01-01' "$work/pair.json"
before=$(fingerprint "$work/pair.json")
mkdir "$work/adir"
expect_output_error "$work/adir" "is a directory" analyze --json "$work/pair.json" --markdown "$work/adir"
[ "$(fingerprint "$work/pair.json")" = "$before" ] || fail "the JSON was replaced although the Markdown failed"
[ -z "$(ls -A "$work/adir")" ] || fail "something was written into the directory"
no_temporaries "$work"

# The same file twice, under any spelling: an error, nothing written.
expect_output_error "$work/same.json" "same file" analyze --json "$work/same.json" --markdown "$work/same.json"
expect_output_error "$work/./same.json" "same file" analyze --json "$work/same.json" --markdown "$work/./same.json"
mkdir "$work/sub"
expect_output_error "$work/sub/../same.json" "same file" analyze --json "$work/same.json" --markdown "$work/sub/../same.json"
[ ! -e "$work/same.json" ] || fail "a file was written although the outputs were the same"
echo keep > "$work/twice.json"
ln -s twice.json "$work/twice-link.json"
expect_output_error "$work/twice-link.json" "same file" analyze --json "$work/twice.json" --markdown "$work/twice-link.json"
[ "$(cat "$work/twice.json")" = keep ] || fail "the file named twice was written"

# Empty names are usage errors, not "not given".
for args in "--json ''" "--markdown ''"; do
  eval "analyze $args" > /dev/null 2> "$work/empty.err"
  code=$?
  [ "$code" -eq 2 ] || fail "analyze $args: exit $code (expected 2)"
  grep -q "must not be empty" "$work/empty.err" || fail "analyze $args: $(cat "$work/empty.err")"
done
"$pcdgen" generate "$spec" -o '' 2> "$work/empty.err"
[ $? -eq 2 ] && grep -q "must not be empty" "$work/empty.err" || fail "generate -o '': $(cat "$work/empty.err")"
"$pcdgen" design "$spec" --fragment '' 2> "$work/empty.err"
[ $? -eq 2 ] && grep -q "must not be empty" "$work/empty.err" || fail "design --fragment '': $(cat "$work/empty.err")"

# Unwritable places: exit 1, a located message, the other output untouched, nothing left behind.
before=$(fingerprint "$work/pair.json")
expect_output_error /dev/null/x.md "not a directory" analyze --json "$work/pair.json" --markdown /dev/null/x.md
echo file > "$work/plainfile"
expect_output_error "$work/plainfile/new/x.md" "plainfile is not a directory" analyze --json "$work/pair.json" --markdown "$work/plainfile/new/x.md"
expect_output_error "$full" "writing failed" analyze --json "$work/pair.json" --markdown "$full"
[ "$(fingerprint "$work/pair.json")" = "$before" ] || fail "the JSON was replaced although the other output failed"
[ -c "$full" ] || fail "$full is no longer a character device"
analyze > "$full" 2> "$work/full.err"
[ $? -eq 1 ] && grep -q "standard output: error: writing failed" "$work/full.err" || fail "stdout to /dev/full: $(cat "$work/full.err")"
if [ "$(id -u)" = 0 ] && command -v setpriv > /dev/null; then
  # Root ignores permissions: run as nobody against a directory nobody may not write.
  mkdir "$work/locked" && chmod 755 "$work/locked"
  cp "$spec" "$work/spec.yaml" && chmod 644 "$work/spec.yaml"
  setpriv --reuid=65534 --regid=65534 --clear-groups "$pcdgen" analyze "$work/spec.yaml" --no-design \
    --json "$work/locked/x.json" -q 2> "$work/locked.err"
  code=$?
  [ "$code" -eq 1 ] || fail "unwritable directory: exit $code: $(cat "$work/locked.err")"
  grep -q "$work/locked/x.json: error: cannot create a file in $work/locked: Permission denied" "$work/locked.err" ||
    fail "unwritable directory: $(cat "$work/locked.err")"
  [ -z "$(ls -A "$work/locked")" ] || fail "something was written into the unwritable directory"
  # In a shared sticky directory (/tmp), a link owned by someone else is not followed.
  mkdir "$work/sticky" && chmod 1777 "$work/sticky"
  ln -s "$work/real/target.json" "$work/sticky/foreign.json" && chown -h 65534:65534 "$work/sticky/foreign.json"
  before=$(fingerprint "$work/real/target.json")
  expect_output_error "$work/sticky/foreign.json" "another user" analyze --json "$work/sticky/foreign.json" -q
  [ "$(fingerprint "$work/real/target.json")" = "$before" ] || fail "a foreign link in a sticky directory was followed"
fi

# kill -9 while a temporary exists (pcdgen holds the JSON's and waits for the FIFO's reader):
# nothing named is left behind, the JSON is not written. Then SIGTERM at the same point.
for sig in KILL TERM; do
  mkfifo "$work/stuck"
  "$pcdgen" analyze "$spec" --no-design --json "$work/killed.json" --markdown "$work/stuck" &
  victim=$!
  for _ in $(seq 300); do  # until the temporary exists: an open, unnamed file in $work
    ls -l "/proc/$victim/fd" 2> /dev/null | grep -q "$work/#" && break
    sleep 0.1
  done
  anonymous=yes
  ls -l "/proc/$victim/fd" 2> /dev/null | grep -q "$work/#" || anonymous=no
  kill -s "$sig" "$victim"
  wait "$victim" 2> /dev/null
  [ ! -e "$work/killed.json" ] || fail "kill -$sig: the JSON was written"
  [ -p "$work/stuck" ] || fail "kill -$sig: the FIFO was replaced"
  if [ $anonymous = yes ]; then
    no_temporaries "$work"
  else  # a file system without O_TMPFILE: only SIGTERM's cleanup can be checked
    echo "note: no anonymous temporary seen in $work (no O_TMPFILE?)"
    [ $sig = KILL ] || no_temporaries "$work"
    find "$work" -maxdepth 1 -name '.pcdgen-*' -delete
  fi
  rm "$work/stuck"
done

# A stale temporary of a process that is gone is removed; a live process's is kept.
touch "$work/.pcdgen-999999999-0123456789abcdef.tmp" "$work/.pcdgen-$$-0123456789abcdef.tmp"
analyze --json "$work/ref2.json" -q || fail "run with stale temporaries failed"
[ ! -e "$work/.pcdgen-999999999-0123456789abcdef.tmp" ] || fail "a stale temporary was not removed"
[ -e "$work/.pcdgen-$$-0123456789abcdef.tmp" ] || fail "a live process's temporary was removed"
rm "$work/.pcdgen-$$-0123456789abcdef.tmp"
no_temporaries "$work"

# generate: the emitted set is checked whole; refused targets leave nothing behind.
"$pcdgen" generate "$spec" -o "$work/gen" -q || fail "generate failed"
[ -s "$work/gen/vertical_coin/vertical_coin.hpp" ] || fail "generate wrote no header"
no_temporaries "$work/gen"
echo file > "$work/notdir"
expect_output_error "$work/notdir/deeper/vertical_coin" "notdir is not a directory" "$pcdgen" generate "$spec" -o "$work/notdir/deeper" -q
mkdir -p "$work/gen2/vertical_coin/vertical_coin.hpp"
expect_output_error "$work/gen2/vertical_coin/vertical_coin.hpp" "is a directory" "$pcdgen" generate "$spec" -o "$work/gen2" -q
expect_output_error "/dev/null/gen/vertical_coin" "is not a directory" "$pcdgen" generate "$spec" -o /dev/null/gen -q

# design: outputs are checked before Ipopt runs; the same file twice or a directory is refused.
expect_output_error "$work/d.yaml" "same file" "$pcdgen" design "$spec" --json "$work/d.yaml" --fragment "$work/d.yaml" -q
expect_output_error "$work/adir" "is a directory" "$pcdgen" design "$spec" --json "$work/d.json" --fragment "$work/adir" -q
[ ! -e "$work/d.json" ] && [ ! -e "$work/d.yaml" ] || fail "design wrote a file although an output was refused"
# An output naming the input spec (any spelling, a symbolic link) is refused and the spec kept.
cp "$spec" "$work/own.yaml"
ln -s own.yaml "$work/own-link.yaml"
before=$(fingerprint "$work/own.yaml")
expect_output_error "$work/./own.yaml" "is the input spec" "$pcdgen" analyze "$work/own.yaml" --no-design --json "$work/./own.yaml"
expect_output_error "$work/own-link.yaml" "is the input spec" "$pcdgen" analyze "$work/own.yaml" --no-design --markdown "$work/own-link.yaml"
expect_output_error "$work/own.yaml" "is the input spec" "$pcdgen" design "$work/own.yaml" --write-spec "$work/own.yaml" -q
[ "$(fingerprint "$work/own.yaml")" = "$before" ] || fail "the input spec was changed"
no_temporaries "$work"
echo "output targets: all checks passed"
