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
Environment (tests/python/CMakeLists.txt): PCDGEN (the built CLI), PCDGEN_SOURCE_DIR. Skips only
when NumPy or pybind11 is missing.
"""

import json
import os
import resource
import shutil
import signal
import stat
import subprocess
import sys
import threading
import time

import pytest

pytest.importorskip("numpy", reason="the compiled module needs it: scripts/install-deps.sh installs python3-numpy")
pytest.importorskip("pybind11", reason="pcdgen.compile needs it: scripts/install-deps.sh installs python3-pybind11")

# The stand-in compiler. Without -o (--version, for the cache key) it runs c++, after appending a
# line to $TEST_EDIT_SPEC once if set: the moment between compile() reading the spec and
# generating from it. With -o it counts the build in $TEST_COMPILES, then with $TEST_HOLD starts a
# sleep, writes "its pid, sleep's pid" there and waits; with $TEST_FAIL fails after writing a
# partial output; otherwise copies the module kept for the same sources (module.cpp and the
# generated headers), or compiles for real and keeps it.
CXX_SCRIPT = r"""#!/bin/sh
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
"""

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


class Cache:
    """The test's tree: the binary, runtime and templates as they are now (all are in the cache key,
    and a rebuild or an edit of the tree during the test would otherwise give later cases another
    entry), the coin's spec, the stand-in compiler, and the children's TMPDIR, which must stay empty."""

    def __init__(self, source, binary, work):
        self.work = work
        self.tmp = os.path.join(work, "tmp")
        os.mkdir(self.tmp)
        self.cli = os.path.join(work, "pcdgen")
        shutil.copy2(binary, self.cli)
        self.runtime = os.path.join(work, "runtime")
        shutil.copytree(os.path.join(source, "runtime"), self.runtime)
        self.templates = os.path.join(work, "templates")
        shutil.copytree(os.path.join(source, "templates"), self.templates)
        self.coin = os.path.join(work, "coin", "vertical_coin.yaml")
        os.mkdir(os.path.dirname(self.coin))
        shutil.copy(os.path.join(source, "systems", "vertical_coin.yaml"), self.coin)
        cxx = os.path.join(work, "cxx.sh")
        with open(cxx, "w") as f:
            f.write(CXX_SCRIPT)
        os.chmod(cxx, 0o755)
        os.mkdir(os.path.join(work, "prebuilt"))
        self.compiles_file = os.path.join(work, "compiles")
        self.env = dict(os.environ, CXX=cxx, TMPDIR=self.tmp, PCDGEN=self.cli, PCDGEN_RUNTIME_DIR=self.runtime,
                        PCDGEN_TEMPLATE_DIR=self.templates, TEST_COMPILES=self.compiles_file,
                        TEST_PREBUILT=os.path.join(work, "prebuilt"), PYTHONDONTWRITEBYTECODE="1")
        for name in ["PCDGEN_CACHE_DIR", "TEST_EDIT_SPEC", "TEST_HOLD", "TEST_FAIL", "PCDGEN_EIGEN_DIR"]:
            self.env.pop(name, None)

    def child(self, spec, build_dir="", timeout=180, limit_memory=False, **env):
        """Runs compile(spec, build_dir) in a new interpreter: (exit status, outcome dict, stderr)."""
        environment = dict(self.env, **env)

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

    def compiles(self):
        try:
            with open(self.compiles_file) as f:
                return len(f.read().splitlines())
        except FileNotFoundError:
            return 0


def mode(path):
    return stat.S_IMODE(os.lstat(path).st_mode)


def expect_error(outcome, kind, needles, what):
    assert kind in outcome.get("error", []) and "PcdgenError" in outcome.get("error", []), \
        "%s: expected a %s (a PcdgenError), got %r" % (what, kind, outcome)
    for needle in needles:
        assert needle in outcome.get("message", ""), "%s: the message %r does not say %r" % (
            what, outcome.get("message"), needle)


@pytest.fixture(scope="module")
def cache(source_dir, pcdgen_binary, tmp_path_factory):
    return Cache(source_dir, pcdgen_binary, str(tmp_path_factory.mktemp("build-cache")))


@pytest.fixture(scope="module")
def base(cache):
    """A cold compile under umask 002 into $PCDGEN_CACHE_DIR, whose parents do not exist yet."""
    directory = os.path.join(cache.work, "umask", "a", "b")
    t = time.monotonic()
    code, outcome, err = cache.child(cache.coin, PCDGEN_CACHE_DIR=directory, TEST_UMASK="002")
    print("compile: cold %.1f s" % (time.monotonic() - t))
    assert code == 0 and "name" in outcome, "the first compile failed (%s): %r\n%s" % (code, outcome, err)
    with open(outcome["file"], "rb") as f:
        good = f.read()
    return dict(outcome, cache=directory, entry=os.path.dirname(outcome["file"]), library=outcome["file"], good=good)


# --- 1, 2. cold and warm -------------------------------------------------------------------------------


def test_cold_compile_makes_private_directories(cache, base):
    """Every directory made under umask 002 is 0700 (makedirs' parents would be 0775, which the command
    line refuses)."""
    assert os.path.dirname(base["entry"]) == os.path.join(base["cache"], "python"), \
        "the entry %s is not in $PCDGEN_CACHE_DIR/python" % base["entry"]
    umask = os.path.join(cache.work, "umask")
    for path in [umask, os.path.join(umask, "a"), base["cache"], os.path.join(base["cache"], "python"), base["entry"]]:
        assert mode(path) == 0o700, "umask 002: %s was made with mode %04o, not 0700" % (path, mode(path))
    assert cache.compiles() == 1, "the cold compile built %d times" % cache.compiles()


def test_warm_compile_imports_the_entry(cache, base):
    """A new process imports the entry as it is."""
    before = cache.compiles()
    mtime = os.stat(base["library"]).st_mtime_ns
    t = time.monotonic()
    code, warm, err = cache.child(cache.coin, PCDGEN_CACHE_DIR=base["cache"])
    print("compile: warm (new process) %.1f s" % (time.monotonic() - t))
    assert code == 0 and warm.get("name") == base["name"] and cache.compiles() == before, \
        "warm compile: %s %r %s" % (code, warm, err)
    assert os.stat(base["library"]).st_mtime_ns == mtime and "not used" not in err, "a valid entry was rebuilt: %s" % err


# --- 3. damaged entries are rebuilt, never imported ------------------------------------------------------


def truncate(cache, base, size):
    with open(base["library"], "r+b") as f:
        f.truncate(size)


def alter(cache, base):
    altered = bytearray(base["good"])
    middle = len(altered) // 2
    altered[middle:middle + 4096] = bytes(b ^ 0x5A for b in altered[middle:middle + 4096])
    with open(base["library"], "r+b") as f:
        f.write(altered)
    assert os.path.getsize(base["library"]) == len(base["good"]), "the altered module has another size"


def symlink(cache, base):
    copy = os.path.join(cache.work, "copy-of-the-module.so")
    with open(copy, "wb") as f:
        f.write(base["good"])
    os.remove(base["library"])
    os.symlink(copy, base["library"])


def unrecord(cache, base):
    record = os.path.join(base["entry"], "module.sha256")
    assert os.path.isfile(record), "the entry has no record of its module"
    os.remove(record)


# Truncated (mapping it is a SIGBUS), empty (an ImportError for ever), the same size with other
# bytes, a symbolic link (even to a good copy of the module), no record.
@pytest.mark.parametrize("damage, needle", [
    (lambda cache, base: truncate(cache, base, 1000), "it has 1000 bytes"),
    (lambda cache, base: truncate(cache, base, 0), "it has 0 bytes"),
    (alter, "content hash differs"),
    (symlink, "symbolic link"),
    (unrecord, "no readable record"),
], ids=["truncated", "empty", "other-bytes-same-size", "symbolic-link", "no-record"])
def test_damaged_module_is_rebuilt(cache, base, damage, needle):
    before = cache.compiles()
    damage(cache, base)
    code, outcome, err = cache.child(cache.coin, PCDGEN_CACHE_DIR=base["cache"])
    assert code == 0 and outcome.get("name") == base["name"], "compile ended %s: %r %s" % (code, outcome, err[-2000:])
    assert needle in err and "rebuilding it" in err, "no warning saying %r: %s" % (needle, err[-2000:])
    assert cache.compiles() == before + 1, "%d builds, not 1" % (cache.compiles() - before)
    assert not os.path.islink(base["library"]), "the symbolic link is still the entry's module"
    with open(base["library"], "rb") as f:
        assert f.read() == base["good"], "the entry's module is not the compiled one afterwards"


# --- 4. unsafe directories, refused before anything is made or imported ---------------------------------


def test_group_writable_parent_refused(cache, base):
    shared = os.path.join(cache.work, "shared")
    os.makedirs(shared, exist_ok=True)
    os.chmod(shared, 0o775)
    code, outcome, err = cache.child(cache.coin, PCDGEN_CACHE_DIR=os.path.join(shared, "cache"))
    expect_error(outcome, "CacheError", [shared + ": error: unsafe build directory", "mode 0775"],
                 "a group-writable parent of PCDGEN_CACHE_DIR")
    assert not os.path.exists(os.path.join(shared, "cache")), "a cache was made inside a group-writable directory"


def test_build_dir_linked_into_group_writable_refused(cache, base):
    shared = os.path.join(cache.work, "shared-for-link")
    inside = os.path.join(shared, "mine")
    os.makedirs(inside, 0o700)
    os.chmod(shared, 0o775)
    os.symlink(inside, os.path.join(cache.work, "link"))
    code, outcome, err = cache.child(cache.coin, os.path.join(cache.work, "link"))
    expect_error(outcome, "CacheError", [shared + ": error: unsafe build directory"],
                 "a build_dir linked into a group-writable directory")
    assert os.listdir(inside) == [], "a link into a group-writable directory was built into: %r" % os.listdir(inside)


def test_sticky_parent_accepted(cache, base):
    """A sticky world-writable parent (as /tmp) is fine."""
    sticky = os.path.join(cache.work, "sticky")
    os.mkdir(sticky)
    os.chmod(sticky, 0o1777)
    code, outcome, err = cache.child(cache.coin, os.path.join(sticky, "cache"))
    assert code == 0 and outcome.get("name") == base["name"], "a sticky parent (as /tmp) was refused: %r %s" % (
        outcome, err)


@pytest.mark.skipif(os.geteuid() != 0, reason="not root: directories owned by another user need chown")
def test_directories_of_another_user_refused(cache, base):
    """A parent or an entry owned by another user (nobody)."""
    foreign = os.path.join(cache.work, "foreign")
    os.makedirs(os.path.join(foreign, "cache"), mode=0o700)
    os.chown(foreign, 65534, 65534)
    code, outcome, err = cache.child(cache.coin, os.path.join(foreign, "cache"))
    expect_error(outcome, "CacheError", [foreign + ": error: unsafe build directory", "another user (uid 65534"],
                 "a parent owned by nobody")
    theirs = os.path.join(cache.work, "theirs", base["name"])
    os.makedirs(theirs, mode=0o700)
    os.chown(theirs, 65534, 65534)
    code, outcome, err = cache.child(cache.coin, os.path.dirname(theirs))
    expect_error(outcome, "CacheError", [theirs + ": error: unsafe build directory", "another user (uid 65534"],
                 "an entry owned by nobody")
    assert os.listdir(theirs) == [], "an entry owned by nobody was built into"


# --- 5. the bytes that were hashed are the bytes built ---------------------------------------------------


def test_spec_edited_during_compile(cache, base):
    """Edited after compile() read it, before it is generated from: the entry holds the bytes that were
    hashed, for this process and every later one."""
    edited = os.path.join(cache.work, "edit", "vertical_coin.yaml")
    os.mkdir(os.path.dirname(edited))
    shutil.copy(cache.coin, edited)
    code, outcome, err = cache.child(edited, os.path.join(cache.work, "edit-cache"), TEST_EDIT_SPEC=edited)
    assert os.path.exists(edited + ".edited"), "the spec was not edited during compile()"
    assert outcome.get("spec_hash") == base["spec_hash"], \
        "a spec edited during compile(): the module is of spec %r, not %r" % (outcome.get("spec_hash"),
                                                                             base["spec_hash"])
    pristine = os.path.join(cache.work, "pristine", "vertical_coin.yaml")
    os.mkdir(os.path.dirname(pristine))
    shutil.copy(cache.coin, pristine)
    code, outcome, err = cache.child(pristine, os.path.join(cache.work, "edit-cache"))
    assert outcome.get("spec_hash") == base["spec_hash"], \
        "the entry a spec was edited under gives spec %r, not %r" % (outcome.get("spec_hash"), base["spec_hash"])


def test_spec_from_a_fifo(cache, base):
    """The spec as a FIFO (readable once)."""
    fifo = os.path.join(cache.work, "fifo", "vertical_coin.yaml")
    os.mkdir(os.path.dirname(fifo))
    os.mkfifo(fifo)
    with open(cache.coin, "rb") as f:
        coin_bytes = f.read()

    def feed():
        with open(fifo, "wb") as w:
            w.write(coin_bytes)

    feeder = threading.Thread(target=feed, daemon=True)
    feeder.start()
    code, outcome, err = cache.child(fifo, os.path.join(cache.work, "fifo-cache"), timeout=90)
    if feeder.is_alive():  # the child never opened it: let the writer go
        os.close(os.open(fifo, os.O_RDONLY | os.O_NONBLOCK))
    assert code == 0 and outcome.get("spec_hash") == base["spec_hash"], "a spec read from a FIFO: %s %r %s" % (
        code, outcome, err[-2000:])


# --- 6. bad input: pcdgen's errors naming the file and the problem, not OSError or MemoryError ---------


def test_missing_spec(cache):
    missing = os.path.join(cache.work, "none.yaml")
    code, outcome, err = cache.child(missing)
    expect_error(outcome, "SpecFileError", [missing + ": error: cannot open the spec file: No such file"],
                 "a missing spec")


def test_directory_as_the_spec(cache):
    code, outcome, err = cache.child(cache.work)
    expect_error(outcome, "SpecFileError", [cache.work + ": error: this is a directory"], "a directory as the spec")


def test_dev_zero_as_the_spec(cache):
    t = time.monotonic()
    code, outcome, err = cache.child("/dev/zero", limit_memory=True)
    expect_error(outcome, "SpecFileError", ["/dev/zero: error: the spec file is larger than 16 MiB"], "/dev/zero")
    assert time.monotonic() - t < 20, "reading /dev/zero took %.1f s" % (time.monotonic() - t)


def test_spec_over_16_mib(cache):
    big = os.path.join(cache.work, "big.yaml")
    with open(big, "wb") as f:
        f.truncate((16 << 20) + 1)
    code, outcome, err = cache.child(big, limit_memory=True)
    expect_error(outcome, "SpecFileError", [big + ": error: the spec file is larger than 16 MiB"], "a 16 MiB + 1 spec")


def test_no_compiler(cache):
    code, outcome, err = cache.child(cache.coin, os.path.join(cache.work, "no-compiler"), CXX="/nonexistent")
    expect_error(outcome, "CompileError", ["cannot run the compiler '/nonexistent'", "No such file"],
                 "CXX=/nonexistent")


def test_spec_with_an_error_names_the_callers_file(cache):
    """The command line read compile()'s private copy, but the message names the caller's file (also
    when the build directory's name needs escapes), and no entry stays."""
    bad = os.path.join(cache.work, "bad coin.yaml")
    with open(cache.coin) as f:
        text = f.read()
    with open(bad, "w") as f:
        f.write(text.replace("phi: u_roll", "psi: u_roll"))
    rejected = os.path.join(cache.work, "rejected\ncache")
    code, outcome, err = cache.child(bad, rejected)
    expect_error(outcome, "CliError", [bad + ":", "'psi' is not a coordinate"], "a spec with an error")
    assert "/spec/" not in outcome.get("message", ""), "the error names compile()'s copy: %r" % outcome.get("message")
    assert os.listdir(rejected) == [], "a rejected spec left %r" % os.listdir(rejected)


def test_failing_compiler_leaves_nothing(cache):
    failing = os.path.join(cache.work, "failing")
    code, outcome, err = cache.child(cache.coin, failing, TEST_FAIL="1")
    expect_error(outcome, "CompileError", ["told to fail"], "a failing compiler")
    assert os.listdir(failing) == [], "a failed build left %r" % os.listdir(failing)


# --- 7. the cache key follows what the build reads ---------------------------------------------------------


def probe(cache, **env):
    """The entry's name, from the failing compiler's command."""
    code, outcome, err = cache.child(cache.coin, os.path.join(cache.work, "probe"), TEST_FAIL="1", **env)
    assert outcome.get("module", "").startswith("pcdgen_ext_"), "probe %r: %r %s" % (env, outcome, err[-2000:])
    return outcome.get("module")


def test_key_follows_the_binarys_content(cache, base):
    """The same path, size and modification time, other bytes (after the ELF image: the program runs
    the same)."""
    binary = os.path.join(cache.work, "bin", "pcdgen")
    os.makedirs(os.path.dirname(binary), exist_ok=True)
    with open(cache.cli, "rb") as f:
        cli_bytes = f.read()
    keys = []
    for trailer in [b"\0" * 8, b"\1" * 8]:
        with open(binary, "wb") as f:
            f.write(cli_bytes + trailer)
        os.chmod(binary, 0o755)
        os.utime(binary, ns=(10**18, 10**18))
        keys.append(probe(cache, PCDGEN=binary))
    assert keys[0] != keys[1], "the cache key ignores the pcdgen binary's content (same size and time): %s" % keys[0]


def test_probe_key_is_the_cold_compiles(cache, base):
    assert probe(cache) == base["name"], "the probe's key is not the cold compile's"


def test_key_follows_the_templates(cache, base):
    templates = os.path.join(cache.work, "other-templates")
    shutil.copytree(cache.templates, templates)
    with open(os.path.join(templates, "system.hpp.mustache"), "a") as f:
        f.write("// another template\n")
    assert probe(cache, PCDGEN_TEMPLATE_DIR=templates) != base["name"], "the cache key ignores the header's template"


def test_key_follows_eigens_directory(cache, base):
    os.symlink("/usr/include/eigen3", os.path.join(cache.work, "eigen"))
    assert probe(cache, PCDGEN_EIGEN_DIR=os.path.join(cache.work, "eigen")) != base["name"], \
        "the cache key ignores Eigen's directory"


# --- 8. SIGINT and SIGTERM while the compiler runs ---------------------------------------------------------


def alive(pid):
    try:
        with open("/proc/%d/stat" % pid) as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_during_the_compile(cache, base, signum):
    """The child ends (by SIGTERM for SIGTERM), the compiler and its own child are gone, nothing is left
    in the build directory or TMPDIR; afterwards the entry builds normally."""
    name = signal.Signals(signum).name
    build_dir = os.path.join(cache.work, "interrupted-" + name)
    hold = os.path.join(cache.work, "hold-" + name)
    process = subprocess.Popen([sys.executable, "-c", CHILD, cache.coin, build_dir],
                               env=dict(cache.env, TEST_HOLD=hold), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    for _ in range(1200):
        if os.path.exists(hold) or process.poll() is not None:
            break
        time.sleep(0.05)
    if not os.path.exists(hold):
        process.kill()
        pytest.fail("the compiler never started: %s" % process.communicate()[1].decode()[-2000:])
    with open(hold) as f:
        pids = [int(p) for p in f.read().split()]
    process.send_signal(signum)
    try:
        _, err = process.communicate(timeout=30)
        stopped = True
    except subprocess.TimeoutExpired:
        process.kill()
        _, err = process.communicate()
        stopped = False
    err = err.decode(errors="replace")
    deadline = time.monotonic() + 5
    while any(alive(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    left = [p for p in pids if alive(p)]
    for p in left:  # the test's own stand-ins
        os.kill(p, signal.SIGKILL)
    assert stopped, "compile() did not stop within 30 s"
    if signum == signal.SIGTERM:
        assert process.returncode == -signal.SIGTERM, "the child ended with %s, not by SIGTERM: %s" % (
            process.returncode, err[-2000:])
    else:
        assert process.returncode != 0 and "KeyboardInterrupt" in err, "%s %s" % (process.returncode, err[-2000:])
    assert not left, "the compiler's processes %r outlived compile()" % left
    files = [os.path.join(d, f) for d, _, fs in os.walk(build_dir) for f in fs]
    assert not files, "the interrupted build left %r" % files
    assert os.listdir(cache.tmp) == [], "TMPDIR holds %r" % os.listdir(cache.tmp)
    code, outcome, err = cache.child(cache.coin, build_dir)
    assert code == 0 and outcome.get("name") == base["name"], "a compile after %s: %s %r %s" % (
        name, code, outcome, err[-2000:])


def test_nothing_left_in_tmpdir(cache):
    """Last: no case left a temporary file in the children's TMPDIR."""
    assert os.listdir(cache.tmp) == [], "temporary files left in TMPDIR: %r" % os.listdir(cache.tmp)
