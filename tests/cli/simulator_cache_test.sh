#!/usr/bin/env bash
# The simulator cache through the real command line: concurrent cold runs
# compile once; a truncated, replaced (script), symlinked or unrecorded binary is rebuilt and never
# run; unsafe cache directories are refused; an empty PCDGEN_CACHE_DIR never means the working
# directory; without a usable location the build is private and removed; SIGTERM/SIGINT stop the
# simulator and remove the temporary files. Builds go through tests/cli/copying_cxx.sh (each
# entry compiled for real once, then copied) and are counted in $work/compiles.
set -euo pipefail
source "$(dirname "$0")/common.sh"
export PCDGEN_TEST_PREBUILT=$3
mkdir "$work/tmp"
export TMPDIR="$work/tmp" CXX="$top/tests/cli/copying_cxx.sh" PCDGEN_TEST_COMPILES="$work/compiles"
export PCDGEN_CACHE_DIR="$work/cache"
spec="$top/systems/vertical_coin.yaml"
compiles() { [ -f "$work/compiles" ] && wc -l < "$work/compiles" || echo 0; }
run() { "$pcdgen" simulate "$spec" --t-final 0.5 --no-plot "$@"; }
tmp_is_empty() { [ -z "$(ls -A "$work/tmp")" ] || fail "temporary files left in TMPDIR: $(ls -A "$work/tmp")"; }

# 1. Two concurrent cold runs: one compiles (held open until the other is seen waiting, at most
#    120 s), the other waits for the lock and then uses that build. Both succeed.
export PCDGEN_TEST_COMPILE_HOLD="$work/a.err $work/b.err"
run --out "$work/a" > "$work/a.out" 2> "$work/a.err" &
first=$!
run --out "$work/b" > "$work/b.out" 2> "$work/b.err" &
second=$!
wait $first || fail "first concurrent run failed: $(cat "$work/a.err")"
wait $second || fail "second concurrent run failed: $(cat "$work/b.err")"
[ "$(compiles)" -eq 1 ] || fail "two concurrent cold runs compiled $(compiles) times"
# grep reads both files itself: `cat a b | grep -q` under pipefail fails when grep matches in a and
# exits before cat writes b (cat dies of SIGPIPE), which a CI run hit.
grep -q "waiting for another pcdgen" "$work/a.err" "$work/b.err" || fail "no run waited for the lock"
unset PCDGEN_TEST_COMPILE_HOLD
grep -q "simulator from cache" "$work/a.err" "$work/b.err" || fail "the waiting run did not use the build"
[ -s "$work/a/vertical_coin-pbvc.csv" ] && [ -s "$work/b/vertical_coin-pbvc.csv" ] || fail "missing CSV"
entry=$(echo "$work"/cache/vertical_coin-*)
[ -d "$entry" ] || fail "no cache entry"
[ "$(stat -c %a "$work/cache")" = 700 ] || fail "cache directory mode $(stat -c %a "$work/cache")"
[ "$(stat -c %a "$entry")" = 700 ] || fail "entry mode $(stat -c %a "$entry")"
[ -f "$entry/simulate.hash" ] || fail "no hash record"
tmp_is_empty

# 2. A truncated binary is rebuilt (and the user told); the run succeeds; the next run uses it.
truncate -s 1000 "$entry/simulate"
run --out "$work/t" -q > /dev/null 2> "$work/t.err" || fail "run after truncation failed: $(cat "$work/t.err")"
grep -q "is not used: it has 1000 bytes" "$work/t.err" || fail "truncation not reported: $(cat "$work/t.err")"
grep -q "rebuilding" "$work/t.err" || fail "rebuild not reported"
[ "$(compiles)" -eq 2 ] || fail "truncated binary: $(compiles) compiles, expected 2"
[ "$(stat -c %s "$entry/simulate")" -gt 1000 ] || fail "binary still truncated"
run --out "$work/t" > /dev/null 2> "$work/t2.err"
grep -q "simulator from cache" "$work/t2.err" || fail "rebuilt entry not reused: $(cat "$work/t2.err")"
[ "$(compiles)" -eq 2 ] || fail "a valid entry was rebuilt"

# 3. A script in place of the binary is never executed, and is rebuilt.
printf '#!/bin/sh\ntouch "%s"\nexit 0\n' "$work/PWNED" > "$entry/simulate"
chmod 755 "$entry/simulate"
run --out "$work/s" -q > /dev/null 2> "$work/s.err" || fail "run after replacement failed: $(cat "$work/s.err")"
[ ! -e "$work/PWNED" ] || fail "the script put in the cache was executed"
grep -q "is not used" "$work/s.err" || fail "replacement not reported: $(cat "$work/s.err")"
[ "$(compiles)" -eq 3 ] || fail "replaced binary: $(compiles) compiles, expected 3"
[ "$(($(wc -l < "$work/s/vertical_coin-pbvc.csv") - 1))" -eq 501 ] || fail "the rebuilt simulator's CSV is wrong"

# 4. A symbolic link in place of the binary, and a missing hash record: rebuilt too.
rm "$entry/simulate"
ln -s /bin/true "$entry/simulate"
run --out "$work/l" -q > /dev/null 2> "$work/l.err" || fail "run after symlink failed: $(cat "$work/l.err")"
grep -q "symbolic link" "$work/l.err" || fail "symlink not reported: $(cat "$work/l.err")"
[ ! -L "$entry/simulate" ] || fail "symlink left in place"
rm "$entry/simulate.hash"
run --out "$work/l" -q > /dev/null 2> "$work/h.err" || fail "run without a record failed"
grep -q "no readable record" "$work/h.err" || fail "missing record not reported: $(cat "$work/h.err")"
[ "$(compiles)" -eq 5 ] || fail "symlink + missing record: $(compiles) compiles, expected 5"

# 5. Unsafe directories are refused (exit 1, clear message, no output), never silently used.
for target in "$work/cache" "$entry"; do
  chmod 770 "$target"
  set +e
  run --out "$work/g" -q > /dev/null 2> "$work/g.err"
  code=$?
  set -e
  chmod 700 "$target"
  [ "$code" -eq 1 ] || fail "group-writable $target: exit $code"
  grep -q "unsafe simulator cache directory: it is group- or world-writable (mode 0770)" "$work/g.err" ||
    fail "group-writable $target: $(cat "$work/g.err")"
  [ ! -e "$work/g" ] || fail "output written despite an unsafe cache"
done
if [ "$(id -u)" -eq 0 ]; then
  chown 65534 "$work/cache"
  set +e
  run --out "$work/g" -q > /dev/null 2> "$work/o.err"
  code=$?
  set -e
  chown 0 "$work/cache"
  [ "$code" -eq 1 ] && grep -q "belongs to another user" "$work/o.err" || fail "foreign cache: $code $(cat "$work/o.err")"
fi
[ "$(compiles)" -eq 5 ] || fail "an unsafe cache was built into"

# 6. An empty PCDGEN_CACHE_DIR is unset: the XDG cache, never the working directory. A relative
#    XDG_CACHE_HOME is ignored (XDG rules): HOME's.
mkdir "$work/cwd" "$work/home"
(cd "$work/cwd" && PCDGEN_CACHE_DIR= XDG_CACHE_HOME="$work/xdg" run --out "$work/e" -q > /dev/null)
[ -z "$(ls -A "$work/cwd")" ] || fail "empty PCDGEN_CACHE_DIR wrote into the working directory: $(ls -A "$work/cwd")"
[ -f "$(echo "$work"/xdg/pcdgen/vertical_coin-*/simulate)" ] || fail "not cached under XDG_CACHE_HOME"
[ "$(stat -c %a "$work/xdg/pcdgen")" = 700 ] || fail "XDG cache mode"
(cd "$work/cwd" && PCDGEN_CACHE_DIR= XDG_CACHE_HOME=relative HOME="$work/home" run --out "$work/e" -q > /dev/null)
[ -z "$(ls -A "$work/cwd")" ] || fail "relative XDG_CACHE_HOME wrote into the working directory"
[ -f "$(echo "$work"/home/.cache/pcdgen/vertical_coin-*/simulate)" ] || fail "not cached under HOME"

# 7. No usable default location (HOME is a file): a private build for this run, removed after.
touch "$work/not-a-directory"
env -u PCDGEN_CACHE_DIR -u XDG_CACHE_HOME HOME="$work/not-a-directory" \
  "$pcdgen" simulate "$spec" --t-final 0.5 --no-plot --out "$work/p" > /dev/null 2> "$work/p.err" ||
  fail "run without a cache failed: $(cat "$work/p.err")"
grep -q "no usable simulator cache" "$work/p.err" || fail "no note about the missing cache: $(cat "$work/p.err")"
grep -q "compiled simulator (not kept)" "$work/p.err" || fail "private build not reported"
[ -s "$work/p/vertical_coin-pbvc.csv" ] || fail "no CSV from the private build"
tmp_is_empty
# ... but an explicit PCDGEN_CACHE_DIR that cannot be made is an error.
set +e
PCDGEN_CACHE_DIR="$work/not-a-directory/cache" run --out "$work/x" -q > /dev/null 2> "$work/x.err"
code=$?
set -e
[ "$code" -eq 1 ] && grep -q "cannot make the simulator cache directory" "$work/x.err" ||
  fail "unusable PCDGEN_CACHE_DIR: $code $(cat "$work/x.err")"

# 8. SIGTERM, and SIGINT (job control on, as at a terminal), in the middle of a long run: pcdgen
#    stops the simulator, removes its temporary directory and ends by that signal; no output.
set -m
for signal in TERM INT; do
  "$pcdgen" simulate "$spec" --t-final 100000 --no-plot -q --out "$work/k" > /dev/null 2>&1 &
  pid=$!
  for _ in $(seq 600); do
    ls "$work/tmp" | grep -q pcdgen-simulate && break
    sleep 0.1
  done
  ls "$work/tmp" | grep -q pcdgen-simulate || fail "the long run never started"
  sleep 0.5
  kill -$signal $pid
  set +e
  wait $pid
  code=$?
  set -e
  expected=$((128 + $(kill -l $signal)))
  [ "$code" -eq "$expected" ] || fail "SIG$signal: exit $code, expected $expected"
  tmp_is_empty
  [ ! -e "$work/k" ] || fail "SIG$signal: output written"
  for _ in $(seq 50); do
    ps -eo args | grep -F "$work/cache" | grep -vq grep || break
    sleep 0.1
  done
  ! ps -eo args | grep -F "$work/cache" | grep -vq grep || fail "SIG$signal: the simulator is still running"
done
set +m

# 9. CXX is split into words, never given to a shell: metacharacters are part of a word.
set +e
CXX="c++;touch $work/PWNED" run --out "$work/c" -q > /dev/null 2> "$work/c.err"
code=$?
set -e
[ ! -e "$work/PWNED" ] || fail "CXX went through a shell"
[ "$code" -eq 3 ] && grep -q "cannot run the compiler 'c++;touch" "$work/c.err" || fail "CXX: $code $(cat "$work/c.err")"
# 10. A simulator that fails (a "compiler" that installs /bin/false): exit 3, no output, no
#     temporary files.
printf '#!/bin/sh\nfor a; do [ "$p" = -o ] && out=$a; p=$a; done\n[ -n "${out:-}" ] || exec c++ "$@"\ncp /bin/false "$out"\n' \
  > "$work/false_cxx"
chmod +x "$work/false_cxx"
set +e
CXX="$work/false_cxx" PCDGEN_CACHE_DIR="$work/false-cache" run --out "$work/f" -q > /dev/null 2> "$work/f.err"
code=$?
set -e
[ "$code" -eq 3 ] && grep -q "the simulator failed (exit 1)" "$work/f.err" || fail "failing simulator: $code $(cat "$work/f.err")"
[ ! -e "$work/f" ] || fail "output directory made for a failed run"
tmp_is_empty

# 11. A compiler that writes its output group-writable (c++ under umask 002): the installed binary
#     is private, so the next run uses it instead of refusing the entry as unsafe.
printf '#!/bin/sh\nfor a; do [ "$p" = -o ] && out=$a; p=$a; done\n"%s" "$@"\n[ -z "${out:-}" ] || chmod 775 "$out"\n' \
  "$top/tests/cli/copying_cxx.sh" > "$work/loose_cxx"
chmod +x "$work/loose_cxx"
CXX="$work/loose_cxx" PCDGEN_CACHE_DIR="$work/loose-cache" run --out "$work/l" -q > /dev/null 2> "$work/l.err" \
  || fail "group-writable compiler output: $(cat "$work/l.err")"
CXX="$work/loose_cxx" PCDGEN_CACHE_DIR="$work/loose-cache" run --out "$work/l" > /dev/null 2> "$work/l2.err" \
  || fail "second run after a group-writable build: $(cat "$work/l2.err")"
grep -q "simulator from cache" "$work/l2.err" || fail "group-writable build not reused: $(cat "$work/l2.err")"
[ "$(stat -c %a "$work"/loose-cache/*/simulate)" = 700 ] || fail "cached binary mode $(stat -c %a "$work"/loose-cache/*/simulate)"
tmp_is_empty
echo "simulator cache: all checks passed"
