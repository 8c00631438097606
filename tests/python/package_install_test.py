"""The Python package installed like one (pyproject.toml; docs/python.md, "Installing the package"):
pip installs the source tree into a fresh virtual environment, offline, and the package, imported
there from another working directory with no PYTHONPATH, finds its binary, runtime headers and
templates by the documented order, refuses unsafe ones, and analyses the vertical coin.

The venv is made with --without-pip and the system's pip is run by the venv's interpreter (the
same install as `V/bin/pip install --no-build-isolation --no-index .`, 10 s quicker: ensurepip is
not run). Run by ctest with PCDGEN (the built command line) and PCDGEN_SOURCE_DIR; it skips
without the venv module, pip, setuptools or wheel (python3-venv, python3-setuptools, python3-wheel:
scripts/install-deps.sh).
"""

import json
import os
import re
import shutil
import subprocess
import sys
import types

import pytest


def _installable():
    try:
        import venv  # noqa: F401
        subprocess.run([sys.executable, "-m", "pip", "--version"], check=True, capture_output=True)
        subprocess.run([sys.executable, "-c", "import setuptools, wheel"], check=True, capture_output=True)
    except (ImportError, subprocess.CalledProcessError) as e:
        return "no venv, pip, setuptools or wheel for %s (%s): scripts/install-deps.sh installs them" % (
            sys.executable, e)
    return None


if _installable():
    pytest.skip(_installable(), allow_module_level=True)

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


@pytest.fixture(scope="module")
def venv(source_dir, pcdgen_binary, tmp_path_factory):
    """A fresh venv with the source tree pip-installed into it, and `git status --ignored` of the tree
    before and after the install."""
    work = str(tmp_path_factory.mktemp("package"))
    v = types.SimpleNamespace(work=work, source=source_dir, binary=os.path.realpath(pcdgen_binary))
    v.dir = os.path.join(work, "venv")
    v.elsewhere = os.path.join(work, "elsewhere")  # the working directory of every use: not the tree
    os.mkdir(v.elsewhere)
    v.python = os.path.join(v.dir, "bin", "python")
    # Nothing of the tree, and no pcdgen on PATH unless a case puts it there.
    v.env = {"PATH": os.path.join(v.dir, "bin") + ":/usr/bin:/bin", "HOME": work, "LANG": "C.UTF-8",
             "PYTHONDONTWRITEBYTECODE": "1", "TMPDIR": work}
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", v.dir], check=True)
    status = ["git", "-C", source_dir, "status", "--porcelain", "--ignored"]
    v.before = subprocess.run(status, capture_output=True, text=True).stdout
    v.install = subprocess.run([v.python, "-m", "pip", "install", "--no-build-isolation", "--no-index",
                                "--no-cache-dir", "--disable-pip-version-check", "-q", source_dir], cwd=v.elsewhere,
                               env=v.env, capture_output=True, text=True, timeout=300)
    v.after = subprocess.run(status, capture_output=True, text=True).stdout
    site = subprocess.run([v.python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, env=v.env).stdout.strip()
    v.package = os.path.join(site, "pcdgen")
    v.data = os.path.join(v.package, "_data")
    v.prefix_binary = os.path.join(v.dir, "bin", "pcdgen")
    v.on_path = os.path.join(work, "on-path")
    os.mkdir(v.on_path)
    os.symlink(v.binary, os.path.join(v.on_path, "pcdgen"))
    return v


def child(v, *arguments, path_dirs=(), **env):
    e = dict(v.env, **env)
    if path_dirs:
        e["PATH"] = ":".join(path_dirs) + ":" + e["PATH"]
    r = subprocess.run([v.python, "-c", CHILD] + list(arguments), cwd=v.elsewhere, env=e, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, "the child failed (%d): %s" % (r.returncode, r.stderr[-3000:])
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.fixture
def prefix_binary(venv):
    """<install prefix>/bin/pcdgen (here the venv, as `make install PREFIX=venv` puts it)."""
    if not os.path.exists(venv.prefix_binary):
        shutil.copy2(venv.binary, venv.prefix_binary)
    os.chmod(venv.prefix_binary, 0o755)
    return venv.prefix_binary


@pytest.fixture
def no_prefix_binary(venv):
    """No binary in the install prefix for the test's duration."""
    kept = venv.prefix_binary + ".kept"
    if os.path.exists(venv.prefix_binary):
        os.rename(venv.prefix_binary, kept)
    yield
    if os.path.exists(kept):
        os.rename(kept, venv.prefix_binary)


def same_file(a, b):
    try:
        with open(a, "rb") as f, open(b, "rb") as g:
            return f.read() == g.read()
    except OSError:
        return False


# --- the install ---------------------------------------------------------------------------------------


def test_pip_installs_offline(venv):
    assert venv.install.returncode == 0, "pip install failed: %s%s" % (venv.install.stdout[-2000:],
                                                                       venv.install.stderr[-3000:])


def test_installing_writes_nothing_into_the_tree(venv):
    assert venv.before == venv.after, "installing wrote into the source tree:\n%s" % "\n".join(
        sorted(set(venv.after.splitlines()) - set(venv.before.splitlines())))


# --- 1. without a binary anywhere --------------------------------------------------------------------------


def test_without_a_binary_the_package_finds_its_data(venv, no_prefix_binary):
    """The package imports and finds its own headers and templates; the binary's absence is the
    package's error, naming where it looked."""
    found = child(venv)
    assert found.get("package") == os.path.join(venv.package, "__init__.py"), \
        "imported from %r, not the venv" % found.get("package")
    assert found.get("runtime_directory") == os.path.join(venv.data, "runtime"), \
        "runtime: %r" % found.get("runtime_directory")
    assert found.get("template_directory") == os.path.join(venv.data, "templates"), "templates: %r" % found
    assert found.get("cli_binary") is None and "no pcdgen binary" in found.get("cli_binary_error", ""), \
        "no binary: %r" % found.get("cli_binary_error")


def test_the_package_data_is_the_trees(venv):
    for name in sorted(os.listdir(os.path.join(venv.source, "runtime", "pcdgen"))) + ["../LICENSE"]:
        assert same_file(os.path.join(venv.source, "runtime", "pcdgen", name),
                         os.path.join(venv.data, "runtime", "pcdgen", name)), \
            "the package's runtime/pcdgen/%s is not the tree's" % name
    for name in sorted(os.listdir(os.path.join(venv.source, "templates"))):
        assert same_file(os.path.join(venv.source, "templates", name), os.path.join(venv.data, "templates", name)), \
            "the package's templates/%s is not the tree's" % name


# --- 2. the order: $PCDGEN first, then <install prefix>/bin/pcdgen, then PATH ---------------------------------


def test_a_binary_on_path_is_found(venv, no_prefix_binary):
    found = child(venv, path_dirs=[venv.on_path])
    assert found.get("cli_binary") == venv.binary, "PATH: %r" % found


def test_the_install_prefix_comes_before_path(venv, prefix_binary, coin_spec):
    """And a real verdict, from the binary found in the prefix: the coin's β = 0 (Lemma 1), so
    Theorems 2 and 3 apply (docs/report-format.md)."""
    found = child(venv, coin_spec, path_dirs=[venv.on_path])
    assert found.get("cli_binary") == prefix_binary, "the install prefix comes before PATH: %r" % found
    assert found.get("system") == "vertical_coin" and found.get("lemma1") == "yes" and found.get("apply") == "yes", \
        "the analysis of the coin: %r" % found


def test_pcdgen_variable_comes_first(venv, prefix_binary):
    found = child(venv, path_dirs=[venv.on_path], PCDGEN=venv.binary)
    assert found.get("cli_binary") == venv.binary, "$PCDGEN comes first: %r" % found


# --- 3. hostile environments and places: refused with LocationError, never skipped for the next place -------


def refused(venv, part, expected, **env):
    found = child(venv, **env)
    error = found.get(part + "_error", "")
    assert found.get(part) is None and "LocationError" in error and expected in error, \
        "%r must be refused (%r): %r" % (env, expected, found)


def test_relative_pcdgen_refused(venv):
    refused(venv, "cli_binary", "not an absolute path", PCDGEN="build/pcdgen")


def test_missing_pcdgen_refused(venv):
    refused(venv, "cli_binary", "No such file", PCDGEN=os.path.join(venv.work, "none"))


def test_world_writable_binary_refused(venv):
    writable = os.path.join(venv.work, "writable-pcdgen")
    shutil.copy2(venv.binary, writable)
    os.chmod(writable, 0o777)
    refused(venv, "cli_binary", "group- or world-writable", PCDGEN=writable)


def test_binary_in_a_world_writable_directory_refused(venv):
    """Anyone may rename the binary away and put another in its place."""
    open_dir = os.path.join(venv.work, "open")
    os.mkdir(open_dir)
    os.chmod(open_dir, 0o777)
    shutil.copy2(venv.binary, os.path.join(open_dir, "pcdgen"))
    refused(venv, "cli_binary", "its parent %s" % open_dir, PCDGEN=os.path.join(open_dir, "pcdgen"))


def test_group_writable_binary_found_in_the_prefix_refused(venv, prefix_binary):
    """A found binary is held to the same rules."""
    os.chmod(prefix_binary, 0o775)
    try:
        refused(venv, "cli_binary", "group- or world-writable")
    finally:
        os.chmod(prefix_binary, 0o755)


@pytest.fixture(scope="module")
def runtime_copy(venv):
    runtime = os.path.join(venv.work, "runtime")
    shutil.copytree(os.path.join(venv.source, "runtime"), runtime)
    return runtime


def test_runtime_with_a_world_writable_header_refused(venv, runtime_copy):
    header = os.path.join(runtime_copy, "pcdgen", "control.hpp")
    os.chmod(header, 0o666)
    try:
        refused(venv, "runtime_directory", "control.hpp", PCDGEN_RUNTIME_DIR=runtime_copy)
    finally:
        os.chmod(header, 0o644)


def test_runtime_without_runtime_hpp_refused(venv):
    refused(venv, "runtime_directory", "has no pcdgen/runtime.hpp",
            PCDGEN_RUNTIME_DIR=os.path.join(venv.source, "templates"))


def test_relative_template_directory_refused(venv):
    refused(venv, "template_directory", "not an absolute path", PCDGEN_TEMPLATE_DIR="templates")


def test_missing_eigen_directory_refused(venv):
    refused(venv, "eigen_include_directory", "No such file", PCDGEN_EIGEN_DIR=os.path.join(venv.work, "no-eigen"))


def test_safe_runtime_and_template_directories_used(venv, runtime_copy):
    templates = os.path.join(venv.source, "templates")
    found = child(venv, PCDGEN_RUNTIME_DIR=runtime_copy, PCDGEN_TEMPLATE_DIR=templates)
    assert found.get("runtime_directory") == runtime_copy and found.get("template_directory") == templates, \
        "a safe $PCDGEN_RUNTIME_DIR and $PCDGEN_TEMPLATE_DIR are used: %r" % found


# --- 4. the layout of `make install PREFIX=P` ---------------------------------------------------------------


def test_make_install_layout(venv):
    """The package in P/share/pcdgen/python, on PYTHONPATH: P/bin/pcdgen and P/include,
    P/share/pcdgen/templates beside it, as the command line finds them."""
    prefix = os.path.join(venv.work, "prefix")
    shutil.copytree(os.path.join(venv.source, "generator", "python", "pcdgen"),
                    os.path.join(prefix, "share", "pcdgen", "python", "pcdgen"),
                    ignore=shutil.ignore_patterns("__pycache__"))
    os.makedirs(os.path.join(prefix, "bin"))
    shutil.copy2(venv.binary, os.path.join(prefix, "bin", "pcdgen"))
    shutil.copytree(os.path.join(venv.source, "runtime", "pcdgen"), os.path.join(prefix, "include", "pcdgen"))
    shutil.copytree(os.path.join(venv.source, "templates"), os.path.join(prefix, "share", "pcdgen", "templates"))
    r = subprocess.run(["/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable, "-c", CHILD],
                       cwd=venv.elsewhere, capture_output=True, text=True, timeout=60,
                       env=dict(venv.env, PATH="/usr/bin:/bin",
                                PYTHONPATH=os.path.join(prefix, "share", "pcdgen", "python")))
    found = json.loads(r.stdout.strip().splitlines()[-1]) if r.returncode == 0 else {"error": r.stderr[-2000:]}
    assert found.get("cli_binary") == os.path.join(prefix, "bin", "pcdgen") \
        and found.get("runtime_directory") == os.path.join(prefix, "include") \
        and found.get("template_directory") == os.path.join(prefix, "share", "pcdgen", "templates"), \
        "make install's layout: %r" % found


# --- 5. one version --------------------------------------------------------------------------------------


def test_one_version(source_dir, pcdgen_binary):
    """The package's, the CMake project's and the binary's."""
    with open(os.path.join(source_dir, "pyproject.toml"), encoding="utf-8") as f:
        package_version = re.search(r'^version = "([^"]+)"', f.read(), re.M).group(1)
    with open(os.path.join(source_dir, "CMakeLists.txt"), encoding="utf-8") as f:
        cmake_version = re.search(r"project\(pcdgen VERSION ([0-9.]+)", f.read()).group(1)
    binary_version = subprocess.run([pcdgen_binary, "--version"], capture_output=True, text=True).stdout.split()[-1]
    assert package_version == cmake_version == binary_version, \
        "versions: pyproject %s, CMake %s, pcdgen %s" % (package_version, cmake_version, binary_version)
