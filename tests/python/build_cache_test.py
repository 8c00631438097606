#!/usr/bin/env python3
"""compile()'s build cache (generator/python/pcdgen/_cache.py, _build.py; docs/python.md, "The
cache"), through the public function in child processes, so that a crash (SIGBUS on a truncated
module), a hang or a signal is observed rather than suffered:
- directories made 0700 under umask 002; unsafe directories anywhere above an entry refused;
- a truncated, emptied, altered, symlinked or unrecorded module is rebuilt, never imported;
- a spec edited while compile() runs, or given as a pipe, builds the bytes that were hashed;
- unreadable specs and a missing compiler raise pcdgen's own errors; a failed build leaves nothing;
- the cache key follows the pcdgen binary's content, the templates and Eigen;
- SIGINT or SIGTERM during the compile leaves no compiler process and no temporary files.

Builds go through a stand-in compiler written below: it compiles each distinct source for real
once (the coin, ~30 s) and then copies that module, so the many rebuilds take a second each.
Environment (tests/python/CMakeLists.txt): PCDGEN (the built CLI), PCDGEN_SOURCE_DIR. Exit 77
(ctest's SKIP_RETURN_CODE) only when NumPy or pybind11 is missing.
"""

import json
import os
import resource
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import threading
import time

try:
    import numpy  # noqa: F401 - the compiled module needs it
    import pybind11  # noqa: F401 - pcdgen.compile needs it
except ImportError as e:
    print("SKIP: %s (scripts/install-deps.sh installs python3-numpy and python3-pybind11)" % e)
    sys.exit(77)

SOURCE = os.environ["PCDGEN_SOURCE_DIR"]
work = tempfile.mkdtemp(prefix="pcdgen-build-cache-test-")
tmp = os.path.join(work, "tmp")  # the children's TMPDIR: it must stay empty
os.mkdir(tmp)
# The binary, runtime and templates as they are now: all are in the cache key, and a rebuild or an
# edit of the tree during the test would otherwise give later cases another entry.
CLI = os.path.join(work, "pcdgen")
shutil.copy2(os.environ["PCDGEN"], CLI)
RUNTIME = os.path.join(work, "runtime")
shutil.copytree(os.path.join(SOURCE, "runtime"), RUNTIME)
TEMPLATES = os.path.join(work, "templates")
shutil.copytree(os.path.join(SOURCE, "templates"), TEMPLATES)
COIN = os.path.join(work, "coin", "vertical_coin.yaml")
os.mkdir(os.path.dirname(COIN))
shutil.copy(os.path.join(SOURCE, "systems", "vertical_coin.yaml"), COIN)
failures = []
started = time.monotonic()

# The stand-in compiler. Without -o (--version, for the cache key) it runs c++, after appending a
# line to $TEST_EDIT_SPEC once if set: the moment between compile() reading the spec and
# generating from it. With -o it counts the build in $TEST_COMPILES, then with $TEST_HOLD starts a
# sleep, writes "its pid, sleep's pid" there and waits; with $TEST_FAIL fails after writing a
# partial output; otherwise copies the module kept for the same sources (module.cpp and the
# generated headers), or compiles for real and keeps it.
CXX = os.path.join(work, "cxx.sh")
with open(CXX, "w") as f:
    f.write(r"""#!/bin/sh
set -eu
out=""; prev=""
for a in "$@"; do [ "$prev" = "-o" ] && out=$a; prev=$a; done
if [ -z "$out" ]; then
  if [ -n "${TEST_EDIT_SPEC:-}" ] && [ ! -e "$TEST_EDIT_SPEC.edited" ]; then
    printf '\n# edited while compile() runs\n' >> "$TEST_EDIT_SPEC"
    : > "$TEST_EDIT_SPEC.edited"
  fi
  exec c++ "$@"
fi
echo "$out" >> "$TEST_COMPILES"
if [ -n "${TEST_HOLD:-}" ]; then
  sleep 1000 &
  echo "$$ $!" > "$TEST_HOLD.part"
  mv "$TEST_HOLD.part" "$TEST_HOLD"
  wait
fi
if [ -n "${TEST_FAIL:-}" ]; then
  echo partial > "$out"
  echo "error: told to fail" >&2
  exit 1
fi
entry=$(dirname "$out")
sum=$( (cat "$entry/module.cpp"; find "$entry/include" -type f -print0 | LC_ALL=C sort -z | xargs -0 cat) |
  sha256sum | cut -c1-32)
keep="$TEST_PREBUILT/$sum"
if [ -f "$keep" ]; then cp "$keep" "$out"; exit 0; fi
c++ "$@"
cp "$out" "$keep.$$"
mv "$keep.$$" "$keep"
""")
os.chmod(CXX, 0o755)
os.mkdir(os.path.join(work, "prebuilt"))
COMPILES = os.path.join(work, "compiles")
BASE_ENV = dict(os.environ, CXX=CXX, TMPDIR=tmp, PCDGEN=CLI, PCDGEN_RUNTIME_DIR=RUNTIME, PCDGEN_TEMPLATE_DIR=TEMPLATES,
                TEST_COMPILES=COMPILES, TEST_PREBUILT=os.path.join(work, "prebuilt"),
                PYTHONDONTWRITEBYTECODE="1")
for name in ["PCDGEN_CACHE_DIR", "TEST_EDIT_SPEC", "TEST_HOLD", "TEST_FAIL", "PCDGEN_EIGEN_DIR"]:
    BASE_ENV.pop(name, None)

# One compile in a child: its outcome as JSON on the last line of standard output.
CHILD = r"""
import json, os, sys, warnings
warnings.simplefilter("always")
os.umask(int(os.environ.get("TEST_UMASK", "022"), 8))
import pcdgen
try:
    m = pcdgen.compile(sys.argv[1], sys.argv[2] or None)
    out = {"name": m.__name__, "spec_hash": m.spec_hash, "file": m.__file__}
except Exception as e:
    argv = getattr(e, "argv", None) or []
    built = argv[argv.index("-o") + 1] if "-o" in argv else ""
    out = {"error": [c.__name__ for c in type(e).__mro__], "message": str(e),
           "module": os.path.basename(os.path.dirname(built))}
print(json.dumps(out))
"""


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def child(spec, build_dir="", timeout=180, limit_memory=False, **env):
    """Runs compile(spec, build_dir) in a new interpreter: (exit status, outcome dict, stderr)."""
    environment = dict(BASE_ENV, **env)

    def limit():
        # /dev/zero read to the end would take the machine's memory, not just this process's.
        resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))

    try:
        r = subprocess.run([sys.executable, "-c", CHILD, spec, build_dir], env=environment, capture_output=True,
                           timeout=timeout, preexec_fn=limit if limit_memory else None)
    except subprocess.TimeoutExpired:
        return None, {}, "timed out after %d s" % timeout
    stdout, stderr = r.stdout.decode(errors="replace"), r.stderr.decode(errors="replace")
    lines = stdout.strip().splitlines()
    try:
        outcome = json.loads(lines[-1]) if lines else {}
    except ValueError:
        outcome = {}
    return r.returncode, outcome, stderr


def compiles():
    try:
        with open(COMPILES) as f:
            return len(f.read().splitlines())
    except FileNotFoundError:
        return 0


def mode(path):
    return stat.S_IMODE(os.lstat(path).st_mode)


def expect_error(outcome, kind, needles, what):
    check(kind in outcome.get("error", []) and "PcdgenError" in outcome.get("error", []),
          "%s: expected a %s (a PcdgenError), got %r" % (what, kind, outcome))
    for needle in needles:
        check(needle in outcome.get("message", ""), "%s: the message %r does not say %r"
              % (what, outcome.get("message"), needle))


# 1. A cold compile under umask 002 into $PCDGEN_CACHE_DIR, whose parents do not exist yet: every
#    directory made is 0700 (makedirs' parents would be 0775, which the command line refuses).
t = time.monotonic()
cache = os.path.join(work, "umask", "a", "b")
code, base, err = child(COIN, PCDGEN_CACHE_DIR=cache, TEST_UMASK="002")
cold = time.monotonic() - t
if code != 0 or "name" not in base:
    print("the first compile failed (%s): %r\n%s" % (code, base, err))
    sys.exit(1)
entry = os.path.dirname(base["file"])
library = base["file"]
check(os.path.dirname(entry) == os.path.join(cache, "python"), "the entry %s is not in $PCDGEN_CACHE_DIR/python"
      % entry)
for path in [os.path.join(work, "umask"), os.path.join(work, "umask", "a"), cache, os.path.join(cache, "python"),
             entry]:
    check(mode(path) == 0o700, "umask 002: %s was made with mode %04o, not 0700" % (path, mode(path)))
check(compiles() == 1, "the cold compile built %d times" % compiles())
with open(library, "rb") as f:
    good = f.read()

# 2. Warm: a new process imports the entry as it is.
mtime = os.stat(library).st_mtime_ns
t = time.monotonic()
code, warm, err = child(COIN, PCDGEN_CACHE_DIR=cache)
warm_seconds = time.monotonic() - t
check(code == 0 and warm.get("name") == base["name"] and compiles() == 1, "warm compile: %s %r %s" % (code, warm, err))
check(os.stat(library).st_mtime_ns == mtime and "not used" not in err, "a valid entry was rebuilt: %s" % err)
print("compile: cold %.1f s, warm (new process) %.1f s" % (cold, warm_seconds))


# 3. Damaged entries are rebuilt, never imported: truncated (mapping it is a SIGBUS), empty (an
#    ImportError for ever), the same size with other bytes, a symbolic link (even to a good copy of
#    the module), no record.
def damaged(what, damage, needle):
    before = compiles()
    damage()
    code, outcome, err = child(COIN, PCDGEN_CACHE_DIR=cache)
    check(code == 0 and outcome.get("name") == base["name"], "%s: compile ended %s: %r %s"
          % (what, code, outcome, err[-2000:]))
    check(needle in err and "rebuilding it" in err, "%s: no warning saying %r: %s" % (what, needle, err[-2000:]))
    check(compiles() == before + 1, "%s: %d builds, not 1" % (what, compiles() - before))
    check(not os.path.islink(library), "%s: the symbolic link is still the entry's module" % what)
    with open(library, "rb") as f:
        check(f.read() == good, "%s: the entry's module is not the compiled one afterwards" % what)


def truncate(size):
    with open(library, "r+b") as f:
        f.truncate(size)


def alter():
    altered = bytearray(good)
    middle = len(altered) // 2
    altered[middle:middle + 4096] = bytes(b ^ 0x5A for b in altered[middle:middle + 4096])
    with open(library, "r+b") as f:
        f.write(altered)
    check(os.path.getsize(library) == len(good), "the altered module has another size")


def symlink():
    copy = os.path.join(work, "copy-of-the-module.so")
    with open(copy, "wb") as f:
        f.write(good)
    os.remove(library)
    os.symlink(copy, library)


damaged("a truncated module", lambda: truncate(1000), "it has 1000 bytes")
damaged("an empty module", lambda: truncate(0), "it has 0 bytes")
damaged("a module with other bytes of the same size", alter, "content hash differs")
damaged("a symbolic link for the module", symlink, "symbolic link")
record = os.path.join(entry, "module.sha256")
check(os.path.isfile(record), "the entry has no record of its module")
damaged("a module without its record", lambda: os.path.exists(record) and os.remove(record), "no readable record")

# 4. Unsafe directories, refused before anything is made or imported: a group-writable parent of
#    $PCDGEN_CACHE_DIR, a build_dir that is a symbolic link into one, a parent or an entry owned
#    by another user (as root). A sticky world-writable parent (as /tmp) is fine.
shared = os.path.join(work, "shared")
os.mkdir(shared)
os.chmod(shared, 0o775)
code, outcome, err = child(COIN, PCDGEN_CACHE_DIR=os.path.join(shared, "cache"))
expect_error(outcome, "CacheError", [shared + ": error: unsafe build directory", "mode 0775"],
             "a group-writable parent of PCDGEN_CACHE_DIR")
check(not os.path.exists(os.path.join(shared, "cache")), "a cache was made inside a group-writable directory")
inside = os.path.join(shared, "mine")
os.mkdir(inside, 0o700)
os.symlink(inside, os.path.join(work, "link"))
code, outcome, err = child(COIN, os.path.join(work, "link"))
expect_error(outcome, "CacheError", [shared + ": error: unsafe build directory"],
             "a build_dir linked into a group-writable directory")
check(os.listdir(inside) == [], "a link into a group-writable directory was built into: %r" % os.listdir(inside))
sticky = os.path.join(work, "sticky")
os.mkdir(sticky)
os.chmod(sticky, 0o1777)
code, outcome, err = child(COIN, os.path.join(sticky, "cache"))
check(code == 0 and outcome.get("name") == base["name"], "a sticky parent (as /tmp) was refused: %r %s"
      % (outcome, err))
if os.geteuid() == 0:
    foreign = os.path.join(work, "foreign")
    os.makedirs(os.path.join(foreign, "cache"), mode=0o700)
    os.chown(foreign, 65534, 65534)
    code, outcome, err = child(COIN, os.path.join(foreign, "cache"))
    expect_error(outcome, "CacheError", [foreign + ": error: unsafe build directory", "another user (uid 65534"],
                 "a parent owned by nobody")
    theirs = os.path.join(work, "theirs", base["name"])
    os.makedirs(theirs, mode=0o700)
    os.chown(theirs, 65534, 65534)
    code, outcome, err = child(COIN, os.path.dirname(theirs))
    expect_error(outcome, "CacheError", [theirs + ": error: unsafe build directory", "another user (uid 65534"],
                 "an entry owned by nobody")
    check(os.listdir(theirs) == [], "an entry owned by nobody was built into")
else:
    print("not root: the cases of directories owned by another user are skipped")

# 5. The spec edited while compile() runs (after it was read, before it is generated from), and
#    the spec as a FIFO (readable once): the entry holds the bytes that were hashed, for this
#    process and every later one.
edited = os.path.join(work, "edit", "vertical_coin.yaml")
os.mkdir(os.path.dirname(edited))
shutil.copy(COIN, edited)
code, outcome, err = child(edited, os.path.join(work, "edit-cache"), TEST_EDIT_SPEC=edited)
check(os.path.exists(edited + ".edited"), "the spec was not edited during compile()")
check(outcome.get("spec_hash") == base["spec_hash"],
      "a spec edited during compile(): the module is of spec %r, not %r"
      % (outcome.get("spec_hash"), base["spec_hash"]))
pristine = os.path.join(work, "pristine", "vertical_coin.yaml")
os.mkdir(os.path.dirname(pristine))
shutil.copy(COIN, pristine)
code, outcome, err = child(pristine, os.path.join(work, "edit-cache"))
check(outcome.get("spec_hash") == base["spec_hash"], "the entry a spec was edited under gives spec %r, not %r"
      % (outcome.get("spec_hash"), base["spec_hash"]))
fifo = os.path.join(work, "fifo", "vertical_coin.yaml")
os.mkdir(os.path.dirname(fifo))
os.mkfifo(fifo)
with open(COIN, "rb") as f:
    coin_bytes = f.read()


def feed():
    with open(fifo, "wb") as w:
        w.write(coin_bytes)


feeder = threading.Thread(target=feed, daemon=True)
feeder.start()
code, outcome, err = child(fifo, os.path.join(work, "fifo-cache"), timeout=90)
check(code == 0 and outcome.get("spec_hash") == base["spec_hash"], "a spec read from a FIFO: %s %r %s"
      % (code, outcome, err[-2000:]))
if feeder.is_alive():  # the child never opened it: let the writer go
    os.close(os.open(fifo, os.O_RDONLY | os.O_NONBLOCK))

# 6. Bad input: pcdgen's errors naming the file and the problem, not OSError or MemoryError; a
#    failed compile leaves no entry behind.
missing = os.path.join(work, "none.yaml")
code, outcome, err = child(missing)
expect_error(outcome, "SpecFileError", [missing + ": error: cannot open the spec file: No such file"], "a missing spec")
code, outcome, err = child(work)
expect_error(outcome, "SpecFileError", [work + ": error: this is a directory"], "a directory as the spec")
t = time.monotonic()
code, outcome, err = child("/dev/zero", limit_memory=True)
expect_error(outcome, "SpecFileError", ["/dev/zero: error: the spec file is larger than 16 MiB"], "/dev/zero")
check(time.monotonic() - t < 20, "reading /dev/zero took %.1f s" % (time.monotonic() - t))
big = os.path.join(work, "big.yaml")
with open(big, "wb") as f:
    f.truncate((16 << 20) + 1)
code, outcome, err = child(big, limit_memory=True)
expect_error(outcome, "SpecFileError", [big + ": error: the spec file is larger than 16 MiB"], "a 16 MiB + 1 spec")
code, outcome, err = child(COIN, os.path.join(work, "no-compiler"), CXX="/nonexistent")
expect_error(outcome, "CompileError", ["cannot run the compiler '/nonexistent'", "No such file"], "CXX=/nonexistent")
# A spec with an error: the command line read compile()'s private copy, but the message names the
# caller's file (also when the build directory's name needs escapes), and no entry stays.
bad = os.path.join(work, "bad coin.yaml")
with open(COIN) as f:
    text = f.read()
with open(bad, "w") as f:
    f.write(text.replace("phi: u_roll", "psi: u_roll"))
rejected = os.path.join(work, "rejected\ncache")
code, outcome, err = child(bad, rejected)
expect_error(outcome, "CliError", [bad + ":", "'psi' is not a coordinate"], "a spec with an error")
check("/spec/" not in outcome.get("message", ""), "the error names compile()'s copy: %r" % outcome.get("message"))
check(os.listdir(rejected) == [], "a rejected spec left %r" % os.listdir(rejected))
failing = os.path.join(work, "failing")
code, outcome, err = child(COIN, failing, TEST_FAIL="1")
expect_error(outcome, "CompileError", ["told to fail"], "a failing compiler")
check(os.listdir(failing) == [], "a failed build left %r" % os.listdir(failing))

# 7. The cache key follows what the build reads: the pcdgen binary's content (the same path, size
#    and modification time, other bytes), the templates the binary renders, Eigen's directory.
#    Probed with the failing compiler, whose command names the entry.
def probe(**env):
    code, outcome, err = child(COIN, os.path.join(work, "probe"), TEST_FAIL="1", **env)
    check(outcome.get("module", "").startswith("pcdgen_ext_"), "probe %r: %r %s" % (env, outcome, err[-2000:]))
    return outcome.get("module")


binary = os.path.join(work, "bin", "pcdgen")
os.mkdir(os.path.dirname(binary))
with open(CLI, "rb") as f:
    cli_bytes = f.read()
for trailer in [b"\0" * 8, b"\1" * 8]:  # bytes after the ELF image: the program runs the same
    with open(binary, "wb") as f:
        f.write(cli_bytes + trailer)
    os.chmod(binary, 0o755)
    os.utime(binary, ns=(10**18, 10**18))
    if trailer[0] == 0:
        first = probe(PCDGEN=binary)
    else:
        second = probe(PCDGEN=binary)
check(first != second, "the cache key ignores the pcdgen binary's content (same size and time): %s" % first)
check(probe() == base["name"], "the probe's key is not the cold compile's")
templates = os.path.join(work, "other-templates")
shutil.copytree(TEMPLATES, templates)
with open(os.path.join(templates, "system.hpp.mustache"), "a") as f:
    f.write("// another template\n")
check(probe(PCDGEN_TEMPLATE_DIR=templates) != base["name"], "the cache key ignores the header's template")
os.symlink("/usr/include/eigen3", os.path.join(work, "eigen"))
check(probe(PCDGEN_EIGEN_DIR=os.path.join(work, "eigen")) != base["name"], "the cache key ignores Eigen's directory")


# 8. SIGINT (KeyboardInterrupt) and SIGTERM while the compiler runs: the child ends (by SIGTERM for
#    SIGTERM), the compiler and its own child are gone, nothing is left in the build directory or
#    TMPDIR; afterwards the entry builds normally.
def alive(pid):
    try:
        with open("/proc/%d/stat" % pid) as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


for signum in [signal.SIGINT, signal.SIGTERM]:
    name = signal.Signals(signum).name
    build_dir = os.path.join(work, "interrupted-" + name)
    hold = os.path.join(work, "hold-" + name)
    process = subprocess.Popen([sys.executable, "-c", CHILD, COIN, build_dir], env=dict(BASE_ENV, TEST_HOLD=hold),
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    for _ in range(1200):
        if os.path.exists(hold) or process.poll() is not None:
            break
        time.sleep(0.05)
    if not os.path.exists(hold):
        process.kill()
        check(False, "%s: the compiler never started: %s" % (name, process.communicate()[1].decode()[-2000:]))
        continue
    with open(hold) as f:
        pids = [int(p) for p in f.read().split()]
    process.send_signal(signum)
    try:
        _, err = process.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        process.kill()
        _, err = process.communicate()
        check(False, "%s: compile() did not stop within 30 s" % name)
    err = err.decode(errors="replace")
    if signum == signal.SIGTERM:
        check(process.returncode == -signal.SIGTERM, "SIGTERM: the child ended with %s, not by SIGTERM: %s"
              % (process.returncode, err[-2000:]))
    else:
        check(process.returncode != 0 and "KeyboardInterrupt" in err, "SIGINT: %s %s"
              % (process.returncode, err[-2000:]))
    deadline = time.monotonic() + 5
    while any(alive(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    left = [p for p in pids if alive(p)]
    check(not left, "%s: the compiler's processes %r outlived compile()" % (name, left))
    for p in left:  # the test's own stand-ins
        os.kill(p, signal.SIGKILL)
    left = [os.path.join(d, f) for d, _, fs in os.walk(build_dir) for f in fs]
    check(not left, "%s: the interrupted build left %r" % (name, left))
    check(os.listdir(tmp) == [], "%s: TMPDIR holds %r" % (name, os.listdir(tmp)))
code, outcome, err = child(COIN, os.path.join(work, "interrupted-SIGTERM"))
check(code == 0 and outcome.get("name") == base["name"], "a compile after SIGTERM: %s %r %s"
      % (code, outcome, err[-2000:]))

check(os.listdir(tmp) == [], "temporary files left in TMPDIR: %r" % os.listdir(tmp))
shutil.rmtree(work, ignore_errors=True)
print("%s in %.1f s" % ("FAIL: %d checks" % len(failures) if failures else "PASS", time.monotonic() - started))
sys.exit(1 if failures else 0)
