"""The Python module's simulate() on a spec with control.obstacles returns the clearance the command
line adds (generator/python/pcdgen/_clearance.py through `pcdgen clearance`, docs/obstacles.md):
one array per obstacle and summary["clearance"], checked against the distances computed here from
the spec's discs (read with PyYAML) and the run's q; clearance=False leaves them out; a spec without
obstacles gets none.

Environment (tests/python/CMakeLists.txt): PCDGEN, PCDGEN_SOURCE_DIR. Skips without NumPy,
pybind11 or PyYAML.
"""

import math
import os

import pytest

yaml = pytest.importorskip("yaml", reason="python3-yaml")


@pytest.fixture(scope="module")
def spec(source_dir):
    return os.path.join(source_dir, "systems", "vertical_coin_obstacles.yaml")


@pytest.fixture(scope="module")
def obstacles(spec):
    with open(spec) as f:
        return yaml.safe_load(f)["control"]["obstacles"]


@pytest.fixture(scope="module")
def module(numpy_and_pybind11, spec, tmp_path_factory):
    import pcdgen

    return pcdgen.compile(spec, str(tmp_path_factory.mktemp("clearance") / "build"))


@pytest.fixture(scope="module")
def run(module):
    return module.simulate(controller="pbvc", t_final=6)


def expected_clearances(module, obstacles, run):
    """The clearance of the robot's disc to each obstacle disc: centre distance less both radii."""
    np = pytest.importorskip("numpy")
    names = list(module.coordinate_names)
    ix, iy = names.index(obstacles["position"][0]), names.index(obstacles["position"][1])
    x, y = run["q"][:, ix], run["q"][:, iy]
    return [np.hypot(x - disc["center"][0], y - disc["center"][1]) - disc["radius"] - obstacles["robot_radius"]
            for disc in obstacles["discs"]]


def test_clearance_arrays_and_least_values(module, obstacles, run):
    np = pytest.importorskip("numpy")
    least, least_to = math.inf, None
    for k, expected in enumerate(expected_clearances(module, obstacles, run)):
        name = "clearance_disc%d" % (k + 1)
        assert name in run, "no %s in the run: %s" % (name, sorted(run))
        ours = run[name]
        assert ours.shape == expected.shape, "%s: shape %s, q's %s" % (name, ours.shape, expected.shape)
        assert np.max(np.abs(ours - expected)) < 1e-12, "%s differs from the distance by %g" % (
            name, np.max(np.abs(ours - expected)))
        block = run["summary"].get("clearance", {}).get("disc%d" % (k + 1), {})
        i = int(np.argmin(expected))
        assert abs(block.get("least", math.nan) - expected[i]) < 1e-12, "%s: least %r, expected %r" % (
            name, block.get("least"), expected[i])
        assert block.get("t") == run["t"][i], "%s: least at t = %r, expected %r" % (name, block.get("t"), run["t"][i])
        if expected[i] < least:
            least, least_to = expected[i], "disc%d" % (k + 1)
    summary = run["summary"].get("clearance", {})
    assert abs(summary.get("least", math.nan) - least) < 1e-12 and summary.get("least_to") == least_to, \
        "summary least %r to %r, expected %r to %r" % (summary.get("least"), summary.get("least_to"), least, least_to)
    assert summary.get("samples") == len(run["t"]) and summary.get("positive") == (least > 0), \
        "summary samples/positive: %r" % summary
    print("clearance over %d samples: least %.4g m to %s" % (len(run["t"]), least, least_to))


def test_clearance_false_leaves_it_out(module):
    plain = module.simulate(controller="pbvc", t_final=1, clearance=False)
    assert not any(k.startswith("clearance_") for k in plain) and "clearance" not in plain["summary"], \
        "clearance=False still has the clearance"


def test_clearance_takes_a_bool(module):
    with pytest.raises(ValueError) as e:
        module.simulate(t_final=1, clearance="yes")
    assert "'clearance' takes True or False" in str(e.value), "clearance='yes': %s" % e.value
