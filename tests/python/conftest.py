"""What the Python tests share (pytest, Debian python3-pytest; docs/testing.md, "The Python tests"):
the pcdgen binary, the source tree, the vertical coin's spec and its compiled module, and the
skip rule ctest relies on.

ctest runs each file alone (`python3 -m pytest -q -p no:cacheprovider FILE`) with PCDGEN and
PCDGEN_SOURCE_DIR set; run directly, PCDGEN_SOURCE_DIR defaults to this tree and PCDGEN to
build/pcdgen in it, and the package (generator/python) is put on the path for this process and for
the processes it starts (Dask's workers import it).

A test whose optional dependency is missing (NumPy, pybind11, Dask, Chromium, …) skips. When every
test of a session skipped, the session exits 77, ctest's SKIP_RETURN_CODE, so that ctest reports
the file "Skipped" and not "Passed" with nothing checked.
"""

import os
import sys

import pytest

SKIPPED = 77  # SKIP_RETURN_CODE of every test in tests/python/CMakeLists.txt

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.environ.get("PCDGEN_SOURCE_DIR") or os.path.join(HERE, "..", ".."))
PACKAGE = os.path.join(SOURCE, "generator", "python")

if HERE not in sys.path:  # browser.py, beside the tests
    sys.path.insert(0, HERE)
if PACKAGE not in os.environ.get("PYTHONPATH", "").split(os.pathsep):
    sys.path.insert(0, PACKAGE)
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (PACKAGE, os.environ.get("PYTHONPATH")) if p)
os.environ.setdefault("PCDGEN_SOURCE_DIR", SOURCE)
if "PCDGEN" not in os.environ and os.path.isfile(os.path.join(SOURCE, "build", "pcdgen")):
    os.environ["PCDGEN"] = os.path.join(SOURCE, "build", "pcdgen")


# --- the skip rule: a session of nothing but skips exits 77 -------------------------------------

_outcomes = {"passed": 0, "failed": 0, "skipped": 0}


def pytest_runtest_logreport(report):
    if report.when == "call" or report.outcome != "passed":  # a skip or error in setup counts too
        _outcomes[report.outcome] += 1


def pytest_collectreport(report):
    if report.outcome in ("skipped", "failed"):  # a module-level importorskip, or an import error
        _outcomes[report.outcome] += 1


def pytest_sessionfinish(session, exitstatus):
    if exitstatus in (pytest.ExitCode.OK, pytest.ExitCode.NO_TESTS_COLLECTED) and _outcomes["skipped"] \
            and not _outcomes["passed"] and not _outcomes["failed"]:
        session.exitstatus = SKIPPED


# --- fixtures --------------------------------------------------------------------------------------


@pytest.fixture(scope="session")
def source_dir():
    """The pcdgen source tree ($PCDGEN_SOURCE_DIR)."""
    return SOURCE


@pytest.fixture(scope="session")
def pcdgen_binary():
    """The built command line ($PCDGEN, else build/pcdgen of the tree)."""
    binary = os.environ.get("PCDGEN")
    if not binary or not os.path.isfile(binary):
        pytest.fail("PCDGEN names no pcdgen binary (%r): set it to the built command line" % binary)
    return binary


@pytest.fixture(scope="session")
def coin_spec(source_dir):
    return os.path.join(source_dir, "systems", "vertical_coin.yaml")


@pytest.fixture(scope="session")
def numpy_and_pybind11():
    """NumPy and pybind11, which pcdgen.compile() and its modules need (python3-numpy, python3-pybind11)."""
    np = pytest.importorskip("numpy", reason="scripts/install-deps.sh installs python3-numpy")
    pytest.importorskip("pybind11", reason="scripts/install-deps.sh installs python3-pybind11")
    return np


@pytest.fixture(scope="session")
def build_dir(tmp_path_factory):
    """compile()'s build directory for the session. Its name holds a quote, a newline and shell
    commands: it reaches the command line, the compiler and the generated file list, and must stay
    a name (pcdgen_module_test.py checks that no PWNED file appears)."""
    return str(tmp_path_factory.mktemp("build") / "build o'brien\n$(touch PWNED) `touch PWNED`")


@pytest.fixture(scope="session")
def coin_module(numpy_and_pybind11, coin_spec, build_dir):
    """systems/vertical_coin.yaml compiled into a Python module (one compile for the session)."""
    import pcdgen

    return pcdgen.compile(coin_spec, build_dir)


@pytest.fixture(scope="module")
def private_cache(tmp_path_factory):
    """A fresh $PCDGEN_CACHE_DIR for the module's tests and the processes they start (a study's
    compile and the command line's): the directory, which is restored afterwards."""
    directory = str(tmp_path_factory.mktemp("cache"))
    saved = os.environ.get("PCDGEN_CACHE_DIR")
    os.environ["PCDGEN_CACHE_DIR"] = directory
    yield directory
    if saved is None:
        os.environ.pop("PCDGEN_CACHE_DIR", None)
    else:
        os.environ["PCDGEN_CACHE_DIR"] = saved
