"""The Python package installed like one (pyproject.toml; docs/python.md, "Installing the package"):
pip installs the source tree into a fresh virtual environment, offline, and the package, imported
there from another working directory with no PYTHONPATH, finds its binary, runtime headers and
templates by the documented order, refuses unsafe ones, and analyses the vertical coin.

The venv is made with --without-pip and the system's pip is run by the venv's interpreter (the
same install as `V/bin/pip install --no-build-isolation --no-index .`, 10 s quicker: ensurepip is
not run). Run by ctest with PCDGEN (the built command line) and PCDGEN_SOURCE_DIR; it skips (77)
without the venv module, pip, setuptools or wheel (python3-venv, python3-setuptools, python3-wheel:
scripts/install-deps.sh).
"""

import atexit
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

SOURCE = os.path.abspath(os.environ.get("PCDGEN_SOURCE_DIR") or os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.path.realpath(os.environ["PCDGEN"])
COIN = os.path.join(SOURCE, "systems", "vertical_coin.yaml")
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL: " + message)
    return condition


try:
    import venv  # noqa: F401
    subprocess.run([sys.executable, "-m", "pip", "--version"], check=True, capture_output=True)
    subprocess.run([sys.executable, "-c", "import setuptools, wheel"], check=True, capture_output=True)
except (ImportError, subprocess.CalledProcessError) as e:
    print("skipped: no venv, pip, setuptools or wheel for %s (%s): scripts/install-deps.sh installs them"
          % (sys.executable, e))
    sys.exit(77)

work = tempfile.mkdtemp(prefix="pcdgen-package-test-")
atexit.register(shutil.rmtree, work, True)
venv_dir = os.path.join(work, "venv")
elsewhere = os.path.join(work, "elsewhere")  # the working directory of every use: not the tree
os.mkdir(elsewhere)
python = os.path.join(venv_dir, "bin", "python")
# Nothing of the tree, and no pcdgen on PATH unless a case puts it there.
BASE_ENV = {"PATH": os.path.join(venv_dir, "bin") + ":/usr/bin:/bin", "HOME": work, "LANG": "C.UTF-8",
            "PYTHONDONTWRITEBYTECODE": "1", "TMPDIR": work}

# The child prints one JSON line: where each part was found, and the error when one was refused.
CHILD = r"""
import json, os, sys
import pcdgen
from pcdgen import _locations
out = {"package": pcdgen.__file__}
for part in ("cli_binary", "runtime_directory", "template_directory", "eigen_include_directory"):
    try:
        out[part] = getattr(_locations, part)()
    except pcdgen.PcdgenError as e:
        out[part] = None
        out[part + "_error"] = "%s: %s" % (type(e).__name__, e)
if len(sys.argv) > 1:
    try:
        report = pcdgen.analyse(sys.argv[1], design=False)
        out["lemma1"] = report["checks"]["lemma1"]["beta_zero"]
        out["apply"] = report["checks"]["theorems_2_3_apply"]
        out["system"] = report["system"]
    except pcdgen.PcdgenError as e:
        out["analyse_error"] = "%s: %s" % (type(e).__name__, e)
print(json.dumps(out))
"""


def child(*arguments, path_dirs=(), **env):
    e = dict(BASE_ENV, **env)
    if path_dirs:
        e["PATH"] = ":".join(path_dirs) + ":" + e["PATH"]
    r = subprocess.run([python, "-c", CHILD] + list(arguments), cwd=elsewhere, env=e, capture_output=True, text=True,
                       timeout=120)
    if not check(r.returncode == 0, "the child failed (%d): %s" % (r.returncode, r.stderr[-3000:])):
        return {}
    return json.loads(r.stdout.strip().splitlines()[-1])


started = time.monotonic()
subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", venv_dir], check=True)
before = subprocess.run(["git", "-C", SOURCE, "status", "--porcelain", "--ignored"], capture_output=True, text=True).stdout
install = subprocess.run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-cache-dir",
                          "--disable-pip-version-check", "-q", SOURCE], cwd=elsewhere, env=BASE_ENV,
                         capture_output=True, text=True, timeout=300)
installed = time.monotonic()
check(install.returncode == 0, "pip install failed: %s%s" % (install.stdout[-2000:], install.stderr[-3000:]))
after = subprocess.run(["git", "-C", SOURCE, "status", "--porcelain", "--ignored"], capture_output=True, text=True).stdout
check(before == after, "installing wrote into the source tree:\n%s" % "\n".join(
    sorted(set(after.splitlines()) - set(before.splitlines()))))
print("venv and pip install: %.1f s" % (installed - started))

site = subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                      capture_output=True, text=True, env=BASE_ENV).stdout.strip()
package = os.path.join(site, "pcdgen")
data = os.path.join(package, "_data")

# 1. Without a binary anywhere: the package imports and finds its own headers and templates; the
#    binary's absence is the package's error, naming where it looked.
found = child()
check(found.get("package") == os.path.join(package, "__init__.py"), "imported from %r, not the venv" % found.get("package"))
check(found.get("runtime_directory") == os.path.join(data, "runtime"), "runtime: %r" % found.get("runtime_directory"))
check(found.get("template_directory") == os.path.join(data, "templates"), "templates: %r" % found)
check(found.get("cli_binary") is None and "no pcdgen binary" in found.get("cli_binary_error", ""),
      "no binary: %r" % found.get("cli_binary_error"))
def same_file(a, b):
    try:
        with open(a, "rb") as f, open(b, "rb") as g:
            return f.read() == g.read()
    except OSError:
        return False


for name in sorted(os.listdir(os.path.join(SOURCE, "runtime", "pcdgen"))) + ["../LICENSE"]:
    check(same_file(os.path.join(SOURCE, "runtime", "pcdgen", name), os.path.join(data, "runtime", "pcdgen", name)),
          "the package's runtime/pcdgen/%s is not the tree's" % name)
for name in sorted(os.listdir(os.path.join(SOURCE, "templates"))):
    check(same_file(os.path.join(SOURCE, "templates", name), os.path.join(data, "templates", name)),
          "the package's templates/%s is not the tree's" % name)

# 2. The order: $PCDGEN first, then <install prefix>/bin/pcdgen (here the venv, as `make install
#    PREFIX=venv` puts it), then PATH.
on_path = os.path.join(work, "on-path")
os.mkdir(on_path)
os.symlink(BINARY, os.path.join(on_path, "pcdgen"))
found = child(path_dirs=[on_path])
check(found.get("cli_binary") == BINARY, "PATH: %r" % found)
prefix_binary = os.path.join(venv_dir, "bin", "pcdgen")
shutil.copy2(BINARY, prefix_binary)
found = child(COIN, path_dirs=[on_path])
check(found.get("cli_binary") == prefix_binary, "the install prefix comes before PATH: %r" % found)
# A real verdict, from the binary found in the prefix: the coin's β = 0 (Lemma 1), so Theorems 2
# and 3 apply (docs/report-format.md).
check(found.get("system") == "vertical_coin" and found.get("lemma1") == "yes" and found.get("apply") == "yes",
      "the analysis of the coin: %r" % found)
found = child(path_dirs=[on_path], PCDGEN=BINARY)
check(found.get("cli_binary") == BINARY, "$PCDGEN comes first: %r" % found)

# 3. Hostile environments and places: refused with LocationError, never skipped for the next place.
def refused(part, expected, **env):
    found = child(**env)
    error = found.get(part + "_error", "")
    check(found.get(part) is None and "LocationError" in error and expected in error,
          "%r must be refused (%r): %r" % (env, expected, found))


refused("cli_binary", "not an absolute path", PCDGEN="build/pcdgen")
refused("cli_binary", "No such file", PCDGEN=os.path.join(work, "none"))
writable = os.path.join(work, "writable-pcdgen")
shutil.copy2(BINARY, writable)
os.chmod(writable, 0o777)
refused("cli_binary", "group- or world-writable", PCDGEN=writable)
open_dir = os.path.join(work, "open")
os.mkdir(open_dir)
os.chmod(open_dir, 0o777)  # anyone may rename the binary away and put another in its place
shutil.copy2(BINARY, os.path.join(open_dir, "pcdgen"))
refused("cli_binary", "its parent %s" % open_dir, PCDGEN=os.path.join(open_dir, "pcdgen"))
os.chmod(prefix_binary, 0o775)  # a found binary is held to the same rules
refused("cli_binary", "group- or world-writable")
os.chmod(prefix_binary, 0o755)
runtime = os.path.join(work, "runtime")
shutil.copytree(os.path.join(SOURCE, "runtime"), runtime)
os.chmod(os.path.join(runtime, "pcdgen", "control.hpp"), 0o666)
refused("runtime_directory", "control.hpp", PCDGEN_RUNTIME_DIR=runtime)
refused("runtime_directory", "has no pcdgen/runtime.hpp", PCDGEN_RUNTIME_DIR=os.path.join(SOURCE, "templates"))
refused("template_directory", "not an absolute path", PCDGEN_TEMPLATE_DIR="templates")
refused("eigen_include_directory", "No such file", PCDGEN_EIGEN_DIR=os.path.join(work, "no-eigen"))
os.chmod(os.path.join(runtime, "pcdgen", "control.hpp"), 0o644)
found = child(PCDGEN_RUNTIME_DIR=runtime, PCDGEN_TEMPLATE_DIR=os.path.join(SOURCE, "templates"))
check(found.get("runtime_directory") == runtime and found.get("template_directory") == os.path.join(SOURCE, "templates"),
      "a safe $PCDGEN_RUNTIME_DIR and $PCDGEN_TEMPLATE_DIR are used: %r" % found)

# 4. The layout of `make install PREFIX=P` (the package in P/share/pcdgen/python, on PYTHONPATH):
#    P/bin/pcdgen and P/include, P/share/pcdgen/templates beside it, as the command line finds them.
prefix = os.path.join(work, "prefix")
shutil.copytree(os.path.join(SOURCE, "generator", "python", "pcdgen"),
                os.path.join(prefix, "share", "pcdgen", "python", "pcdgen"), ignore=shutil.ignore_patterns("__pycache__"))
os.makedirs(os.path.join(prefix, "bin"))
shutil.copy2(BINARY, os.path.join(prefix, "bin", "pcdgen"))
shutil.copytree(os.path.join(SOURCE, "runtime", "pcdgen"), os.path.join(prefix, "include", "pcdgen"))
shutil.copytree(os.path.join(SOURCE, "templates"), os.path.join(prefix, "share", "pcdgen", "templates"))
r = subprocess.run(["/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable, "-c", CHILD],
                   cwd=elsewhere, capture_output=True, text=True, timeout=60,
                   env=dict(BASE_ENV, PATH="/usr/bin:/bin", PYTHONPATH=os.path.join(prefix, "share", "pcdgen", "python")))
found = json.loads(r.stdout.strip().splitlines()[-1]) if r.returncode == 0 else {"error": r.stderr[-2000:]}
check(found.get("cli_binary") == os.path.join(prefix, "bin", "pcdgen")
      and found.get("runtime_directory") == os.path.join(prefix, "include")
      and found.get("template_directory") == os.path.join(prefix, "share", "pcdgen", "templates"),
      "make install's layout: %r" % found)

# 5. One version: the package's, the CMake project's and the binary's.
with open(os.path.join(SOURCE, "pyproject.toml"), encoding="utf-8") as f:
    package_version = re.search(r'^version = "([^"]+)"', f.read(), re.M).group(1)
with open(os.path.join(SOURCE, "CMakeLists.txt"), encoding="utf-8") as f:
    cmake_version = re.search(r"project\(pcdgen VERSION ([0-9.]+)", f.read()).group(1)
binary_version = subprocess.run([BINARY, "--version"], capture_output=True, text=True).stdout.split()[-1]
check(package_version == cmake_version == binary_version,
      "versions: pyproject %s, CMake %s, pcdgen %s" % (package_version, cmake_version, binary_version))

print("%.1f s in all" % (time.monotonic() - started))
if failures:
    print("%d failures" % len(failures))
    sys.exit(1)
print("passed")
