"""The Python module's simulate(plant="mujoco") (runtime/pcdgen/python_mujoco.hpp, docs/python.md)
against `pcdgen simulate --plant mujoco` on the same spec, both run here: the coin's PBVC on MuJoCo
gives the CLI's samples (the CSV's q and u bit for bit), t_stop, final state and the MuJoCo summary
(slip, friction cone, plant), at the spec's friction and at --friction 0.1; and the errors are the
CLI's: a spec without a plant block, a missing MJCF, an MJCF without a mapped joint, --friction
without the MuJoCo plant, realism on it.

Environment (tests/python/CMakeLists.txt): PCDGEN, PCDGEN_SOURCE_DIR. Skips when NumPy, pybind11
or MuJoCo's header is missing.
"""

import csv
import json
import os
import shutil
import subprocess
import threading

import pytest

np = pytest.importorskip("numpy", reason="scripts/install-deps.sh installs python3-numpy")
pytest.importorskip("pybind11", reason="scripts/install-deps.sh installs python3-pybind11")

import pcdgen  # noqa: E402
from pcdgen import _build  # noqa: E402

if _build._mujoco_header()[0] is None:
    pytest.skip("MuJoCo's header is not installed (libmujoco-dev)", allow_module_level=True)


class Coin:
    """The coin and its MJCF in a folder of the test's (the MJCF is edited and removed by tests,
    which put it back), and a copy without its plant block."""

    def __init__(self, source, work, binary):
        self.work, self.binary = work, binary
        self.spec = os.path.join(work, "coin", "vertical_coin.yaml")
        self.mjcf = os.path.join(work, "coin", "mjcf", "vertical_coin.xml")
        os.makedirs(os.path.dirname(self.mjcf))
        shutil.copy(os.path.join(source, "systems", "vertical_coin.yaml"), self.spec)
        shutil.copy(os.path.join(source, "systems", "mjcf", "vertical_coin.xml"), self.mjcf)
        with open(self.spec) as f:
            self.lines = f.read().split("\n")
        # The copy without its plant block (as tests/mujoco/simulate_mujoco_cli_test.sh makes it).
        self.none = os.path.join(work, "none", "vertical_coin.yaml")
        os.makedirs(os.path.dirname(self.none))
        with open(self.none, "w") as f:
            skip = False
            for line in self.lines:
                if line.startswith("plant:"):
                    skip = True
                    continue
                if skip and line and not line.startswith(" "):
                    skip = False
                if not skip:
                    f.write(line + "\n")

    def line_of(self, text):
        return next(i + 1 for i, line in enumerate(self.lines) if text in line)

    def cli(self, spec, *options, label, plant="mujoco"):
        """`pcdgen simulate SPEC OPTIONS --plant PLANT`: (exit status, stderr, CSV columns, summary)."""
        out = os.path.join(self.work, "cli-" + label)
        env = dict(os.environ, PCDGEN_CACHE_DIR=os.path.join(self.work, "cli-cache"))
        argv = [self.binary, "simulate", spec, "--plant", plant, "--no-plot", "-q", "--out", out] + list(options)
        r = subprocess.run(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            return r.returncode, r.stderr, None, None
        controller = options[options.index("--controller") + 1] if "--controller" in options else "pbvc"
        stem = os.path.join(out, "vertical_coin-%s-mujoco" % controller)
        with open(stem + ".csv", newline="") as f:
            rows = list(csv.reader(f))
        columns = {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}
        with open(stem + ".json") as f:
            return 0, r.stderr, columns, json.load(f)


def python_error(action):
    try:
        action()
    except ValueError as e:
        return str(e)
    except Exception as e:  # noqa: BLE001 - the caller asserts on the text
        return "%s: %s" % (type(e).__name__, e)
    return None


def cli_error(stderr):
    """The CLI's message: its error line without the "pcdgen: " prefix of a usage error."""
    lines = [line for line in stderr.split("\n") if "error: " in line]
    return lines[0] if lines else stderr


@pytest.fixture(scope="module")
def coin(source_dir, pcdgen_binary, tmp_path_factory):
    return Coin(source_dir, str(tmp_path_factory.mktemp("mujoco-module")), pcdgen_binary)


@pytest.fixture(scope="module")
def base_and_module(coin):
    """The CLI's PBVC run on MuJoCo and the module's compile at once (two cores)."""
    results = {}
    worker = threading.Thread(target=lambda: results.update(
        base=coin.cli(coin.spec, "--controller", "pbvc", "--t-final", "8", label="base")))
    worker.start()
    try:
        module = pcdgen.compile(coin.spec, os.path.join(coin.work, "build"))
    finally:
        worker.join()
    return results["base"], module


@pytest.fixture(scope="module")
def module(base_and_module):
    return base_and_module[1]


def test_the_module_has_the_plant(module):
    assert module.has_mujoco_plant, "the coin's module has no MuJoCo plant"


def test_pbvc_on_mujoco_is_the_command_lines(base_and_module):
    (status, stderr, columns, summary), module = base_and_module
    assert status == 0, "the CLI's MuJoCo run failed (%d): %s" % (status, stderr)
    run = module.simulate(plant="mujoco", controller="pbvc", t_final=8)
    s = run["summary"]
    assert not any(k.startswith("clearance") for k in list(run) + list(s)), "the coin (no obstacles) has a clearance"
    assert s["converged"] and summary["converged"], "the coin's PBVC did not converge on MuJoCo"
    for key in ["t_stop", "converged", "samples", "status", "error_final", "phi_s_final", "max_constraint_residual",
                "slip", "friction_cone", "plant", "mujoco_unstable"]:
        assert s.get(key) == summary.get(key), "summary %s: Python %r, the CLI's %r" % (key, s.get(key),
                                                                                       summary.get(key))
    assert run["q"].shape[0] == len(columns["t"]), "%d samples, the CLI's CSV %d" % (run["q"].shape[0],
                                                                                      len(columns["t"]))
    # The CSV's numbers are shortest round-trip decimals: the same run is equal bit for bit.
    for i, name in enumerate(module.coordinate_names):
        assert np.array_equal(run["q"][:, i], columns[name]), "q %s differs from the CLI's CSV" % name
    for i, name in enumerate(module.input_names):
        assert np.array_equal(run["u"][:, i], columns[name]), "u %s differs from the CLI's CSV" % name
    print("coin PBVC on MuJoCo: t_stop = %s s, final state %s, slip peak %.4g m/s: the CLI's" % (
        s["t_stop"], run["q"][-1], s["slip"]["peak"]))


def test_low_friction_is_the_command_lines(coin, module):
    """--friction 0.1 as friction=0.1: the CLI's slip (not zero) and cone figures."""
    status, stderr, columns, summary = coin.cli(coin.spec, "--controller", "pbvc", "--t-final", "8", "--friction",
                                                "0.1", label="low")
    low = module.simulate(plant="mujoco", t_final=8, friction=0.1)["summary"]
    assert status in (0, 4) or summary is None, "the CLI's low-friction run: %d %s" % (status, stderr)
    if summary:
        for key in ["slip", "friction_cone", "plant", "t_stop", "samples"]:
            assert low.get(key) == summary.get(key), "friction 0.1: %s: Python %r, the CLI's %r" % (
                key, low.get(key), summary.get(key))
    assert low["slip"]["fraction"] > 0 and low["plant"]["friction"] == 0.1, \
        "friction 0.1 shows no slip: %r" % low["slip"]


def test_friction_needs_the_mujoco_plant(coin, module):
    status, stderr, _, _ = coin.cli(coin.spec, "--friction", "0.5", label="friction", plant="ideal")
    message = python_error(lambda: module.simulate(friction=0.5))
    assert status == 1 and "--friction needs --plant mujoco" in stderr, "CLI --friction alone: %d %s" % (status,
                                                                                                       stderr)
    assert message == "friction needs plant='mujoco'", "friction alone: %r" % message


@pytest.mark.parametrize("bad", [0, -1, 11, float("nan"), float("inf"), True, "0.5"], ids=repr)
def test_bad_friction_refused(module, bad):
    message = python_error(lambda: module.simulate(plant="mujoco", friction=bad))
    assert message is not None and "friction" in message, "friction=%r: %r" % (bad, message)


def test_unknown_plant_refused(module):
    message = python_error(lambda: module.simulate(plant="mujoko"))
    assert message == "plant is ideal or mujoco, not 'mujoko'", "plant='mujoko': %r" % message


def test_realism_refused_on_mujoco(module):
    message = python_error(lambda: module.simulate(plant="mujoco", realism=True))
    assert message is not None and "realism (sensor noise, parameter spread) is the built-in plant's" in message, \
        "realism on MuJoCo: %r" % message


def test_parameters_refused_on_mujoco(module):
    message = python_error(lambda: module.simulate(plant="mujoco", parameters={"m": 3.0}))
    assert message is not None and "runs the spec's parameters" in message, "parameters on MuJoCo: %r" % message


def test_missing_joint_located_as_the_cli_says(coin, module):
    """An MJCF whose roll joint has another name: located at the spec's mapping, as the CLI says it."""
    with open(coin.mjcf) as f:
        xml = f.read()
    try:
        with open(coin.mjcf, "w") as f:
            f.write(xml.replace('"coin_roll"', '"coin_rolling"'))
        status, stderr, _, _ = coin.cli(coin.spec, label="joint")
        message = python_error(lambda: module.simulate(plant="mujoco", t_final=1))
    finally:
        with open(coin.mjcf, "w") as f:
            f.write(xml)
    line = coin.line_of("coin_roll")
    assert status == 1 and message == cli_error(stderr), "missing joint: Python %r, the CLI's %r" % (message, stderr)
    assert message is not None and message.startswith("%s:%d:" % (coin.spec, line)) \
        and "no joint 'coin_roll'" in message, "missing joint not located: %r" % message


def test_missing_mjcf_located_as_the_cli_says(coin, module):
    """The MJCF gone: refused at plant.mjcf, as the CLI refuses it; the built-in plant still runs."""
    kept = coin.mjcf + ".kept"
    os.rename(coin.mjcf, kept)
    try:
        status, stderr, _, _ = coin.cli(coin.spec, label="alone")
        message = python_error(lambda: module.simulate(plant="mujoco", t_final=1))
        ideal = module.simulate(t_final=1)["summary"]["status"]
    finally:
        os.rename(kept, coin.mjcf)
    line = coin.line_of("mjcf:")
    assert status == 1 and message == cli_error(stderr), "missing MJCF: Python %r, the CLI's %r" % (message, stderr)
    assert message is not None and message.startswith("%s:%d:" % (coin.spec, line)) \
        and "'plant.mjcf': cannot open" in message, "missing MJCF not located: %r" % message
    assert ideal == "ok", "the built-in plant needs the MJCF"


def test_spec_without_plant_block(coin):
    status, stderr, _, _ = coin.cli(coin.none, label="none")
    plain = pcdgen.compile(coin.none, os.path.join(coin.work, "build"))
    assert not plain.has_mujoco_plant, "a spec without a plant block has a MuJoCo plant"
    message = python_error(lambda: plain.simulate(plant="mujoco"))
    needs = "needs the spec's 'plant' block (mjcf:, joints:, actuators:)"
    assert status == 1 and "--plant mujoco " + needs in stderr, "CLI without a plant block: %d %s" % (status, stderr)
    assert message == "plant='mujoco' " + needs, "no plant block: %r" % message


def test_without_mujoco_header_the_module_says_so(coin, module, monkeypatch):
    """Without MuJoCo's header the coin's module is built without the plant, and says so."""
    monkeypatch.setattr(_build, "MUJOCO_HEADERS", [os.path.join(coin.work, "no", "mujoco.h")])
    bare = pcdgen.compile(coin.spec, os.path.join(coin.work, "build"))
    assert bare is not module and not bare.has_mujoco_plant, "the module without MuJoCo's header has the plant"
    message = python_error(lambda: bare.simulate(plant="mujoco"))
    assert message is not None and "needs MuJoCo, whose header" in message and "libmujoco-dev" in message, \
        "without MuJoCo: %r" % message
    assert bare.simulate(t_final=1)["summary"]["status"] == "ok", "the module without MuJoCo does not run"
