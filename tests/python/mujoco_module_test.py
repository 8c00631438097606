#!/usr/bin/env python3
"""The Python module's simulate(plant="mujoco") (runtime/pcdgen/python_mujoco.hpp, docs/python.md)
against `pcdgen simulate --plant mujoco` on the same spec, both run here: the coin's PBVC on MuJoCo
gives the CLI's samples (the CSV's q and u bit for bit), t_stop, final state and the MuJoCo summary
(slip, friction cone, plant), at the spec's friction and at --friction 0.1; and the errors are the
CLI's: a spec without a plant block, a missing MJCF, an MJCF without a mapped joint, --friction
without the MuJoCo plant, realism on it.

Environment (tests/python/CMakeLists.txt): PCDGEN, PCDGEN_SOURCE_DIR. Exit 77 (skip) when NumPy,
pybind11 or MuJoCo's header is missing.
"""

import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading

try:
    import numpy as np
    import pybind11  # noqa: F401 - pcdgen.compile needs it
except ImportError as e:
    print("SKIP: %s (scripts/install-deps.sh installs python3-numpy and python3-pybind11)" % e)
    sys.exit(77)

import pcdgen
from pcdgen import _build

if _build._mujoco_header()[0] is None:
    print("SKIP: MuJoCo's header is not installed (libmujoco-dev)")
    sys.exit(77)

SOURCE = os.environ["PCDGEN_SOURCE_DIR"]
CLI = os.environ["PCDGEN"]
work = tempfile.mkdtemp(prefix="pcdgen-mujoco-module-test-")
failures = []

# The coin and its MJCF in a folder of the test's: the MJCF is edited and removed below.
COIN = os.path.join(work, "coin", "vertical_coin.yaml")
MJCF = os.path.join(work, "coin", "mjcf", "vertical_coin.xml")
os.makedirs(os.path.dirname(MJCF))
shutil.copy(os.path.join(SOURCE, "systems", "vertical_coin.yaml"), COIN)
shutil.copy(os.path.join(SOURCE, "systems", "mjcf", "vertical_coin.xml"), MJCF)
with open(COIN) as f:
    spec_lines = f.read().split("\n")
# The copy without its plant block (as tests/mujoco/simulate_mujoco_cli_test.sh makes it).
NONE = os.path.join(work, "none", "vertical_coin.yaml")
os.makedirs(os.path.dirname(NONE))
with open(NONE, "w") as f:
    skip = False
    for line in spec_lines:
        if line.startswith("plant:"):
            skip = True
            continue
        if skip and line and not line.startswith(" "):
            skip = False
        if not skip:
            f.write(line + "\n")


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def cli(spec, *options, label, plant="mujoco"):
    """`pcdgen simulate SPEC OPTIONS --plant PLANT`: (exit status, stderr, CSV columns, summary)."""
    out = os.path.join(work, "cli-" + label)
    env = dict(os.environ, PCDGEN_CACHE_DIR=os.path.join(work, "cli-cache"))
    argv = [CLI, "simulate", spec, "--plant", plant, "--no-plot", "-q", "--out", out] + list(options)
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
    except Exception as e:  # noqa: BLE001 - reported as a failure
        return "%s: %s" % (type(e).__name__, e)
    return None


def cli_error(stderr):
    """The CLI's message: its error line without the "pcdgen: " prefix of a usage error."""
    lines = [line for line in stderr.split("\n") if "error: " in line]
    return lines[0] if lines else stderr


# The CLI's run and the module's compile at once (two cores).
results = {}
worker = threading.Thread(target=lambda: results.update(
    base=cli(COIN, "--controller", "pbvc", "--t-final", "8", label="base")))
worker.start()
coin = pcdgen.compile(COIN, os.path.join(work, "build"))
worker.join()
check(coin.has_mujoco_plant, "the coin's module has no MuJoCo plant")

status, stderr, columns, summary = results["base"]
check(status == 0, "the CLI's MuJoCo run failed (%d): %s" % (status, stderr))
run = coin.simulate(plant="mujoco", controller="pbvc", t_final=8)
s = run["summary"]
check(not any(k.startswith("clearance") for k in list(run) + list(s)), "the coin (no obstacles) has a clearance")
if summary:
    check(s["converged"] and summary["converged"], "the coin's PBVC did not converge on MuJoCo")
    for key in ["t_stop", "converged", "samples", "status", "error_final", "phi_s_final", "max_constraint_residual",
                "slip", "friction_cone", "plant", "mujoco_unstable"]:
        check(s.get(key) == summary.get(key), "summary %s: Python %r, the CLI's %r" % (key, s.get(key),
                                                                                      summary.get(key)))
    check(run["q"].shape[0] == len(columns["t"]), "%d samples, the CLI's CSV %d" % (run["q"].shape[0],
                                                                                     len(columns["t"])))
    # The CSV's numbers are shortest round-trip decimals: the same run is equal bit for bit.
    for i, name in enumerate(coin.coordinate_names):
        check(np.array_equal(run["q"][:, i], columns[name]), "q %s differs from the CLI's CSV" % name)
    for i, name in enumerate(coin.input_names):
        check(np.array_equal(run["u"][:, i], columns[name]), "u %s differs from the CLI's CSV" % name)
    print("coin PBVC on MuJoCo: t_stop = %s s, final state %s, slip peak %.4g m/s: the CLI's" % (
        s["t_stop"], run["q"][-1], s["slip"]["peak"]))

# --friction 0.1 as friction=0.1: the CLI's slip (not zero) and cone figures.
status, stderr, columns, summary = cli(COIN, "--controller", "pbvc", "--t-final", "8", "--friction", "0.1",
                                       label="low")
low = coin.simulate(plant="mujoco", t_final=8, friction=0.1)["summary"]
check(status in (0, 4) or summary is None, "the CLI's low-friction run: %d %s" % (status, stderr))
if summary:
    for key in ["slip", "friction_cone", "plant", "t_stop", "samples"]:
        check(low.get(key) == summary.get(key), "friction 0.1: %s: Python %r, the CLI's %r" % (key, low.get(key),
                                                                                              summary.get(key)))
check(low["slip"]["fraction"] > 0 and low["plant"]["friction"] == 0.1,
      "friction 0.1 shows no slip: %r" % low["slip"])

# The errors, each the CLI's own message (in Python's spelling where it names an option).
status, stderr, _, _ = cli(COIN, "--friction", "0.5", label="friction", plant="ideal")
message = python_error(lambda: coin.simulate(friction=0.5))
check(status == 1 and "--friction needs --plant mujoco" in stderr, "CLI --friction alone: %d %s" % (status, stderr))
check(message == "friction needs plant='mujoco'", "friction alone: %r" % message)
for bad in [0, -1, 11, float("nan"), float("inf"), True, "0.5"]:
    message = python_error(lambda: coin.simulate(plant="mujoco", friction=bad))
    check(message is not None and "friction" in message, "friction=%r: %r" % (bad, message))
message = python_error(lambda: coin.simulate(plant="mujoko"))
check(message == "plant is ideal or mujoco, not 'mujoko'", "plant='mujoko': %r" % message)
message = python_error(lambda: coin.simulate(plant="mujoco", realism=True))
check(message is not None and "realism (sensor noise, parameter spread) is the built-in plant's" in message,
      "realism on MuJoCo: %r" % message)
message = python_error(lambda: coin.simulate(plant="mujoco", parameters={"m": 3.0}))
check(message is not None and "runs the spec's parameters" in message, "parameters on MuJoCo: %r" % message)

# An MJCF whose roll joint has another name: located at the spec's mapping, as the CLI says it.
with open(MJCF) as f:
    xml = f.read()
with open(MJCF, "w") as f:
    f.write(xml.replace('"coin_roll"', '"coin_rolling"'))
status, stderr, _, _ = cli(COIN, label="joint")
message = python_error(lambda: coin.simulate(plant="mujoco", t_final=1))
line = next(i + 1 for i, text in enumerate(spec_lines) if "coin_roll" in text)
check(status == 1 and message == cli_error(stderr), "missing joint: Python %r, the CLI's %r" % (message, stderr))
check(message is not None and message.startswith("%s:%d:" % (COIN, line)) and "no joint 'coin_roll'" in message,
      "missing joint not located: %r" % message)

# The MJCF gone: refused at plant.mjcf, as the CLI refuses it; the built-in plant still runs.
os.remove(MJCF)
status, stderr, _, _ = cli(COIN, label="alone")
message = python_error(lambda: coin.simulate(plant="mujoco", t_final=1))
line = next(i + 1 for i, text in enumerate(spec_lines) if "mjcf:" in text)
check(status == 1 and message == cli_error(stderr), "missing MJCF: Python %r, the CLI's %r" % (message, stderr))
check(message is not None and message.startswith("%s:%d:" % (COIN, line)) and "'plant.mjcf': cannot open" in message,
      "missing MJCF not located: %r" % message)
check(coin.simulate(t_final=1)["summary"]["status"] == "ok", "the built-in plant needs the MJCF")

# A spec without a plant block: the CLI's message.
status, stderr, _, _ = cli(NONE, label="none")
plain = pcdgen.compile(NONE, os.path.join(work, "build"))
check(not plain.has_mujoco_plant, "a spec without a plant block has a MuJoCo plant")
message = python_error(lambda: plain.simulate(plant="mujoco"))
needs = "needs the spec's 'plant' block (mjcf:, joints:, actuators:)"
check(status == 1 and "--plant mujoco " + needs in stderr, "CLI without a plant block: %d %s" % (status, stderr))
check(message == "plant='mujoco' " + needs, "no plant block: %r" % message)

# Without MuJoCo's header the coin's module is built without the plant, and says so.
_build.MUJOCO_HEADERS = [os.path.join(work, "no", "mujoco.h")]
bare = pcdgen.compile(COIN, os.path.join(work, "build"))
check(bare is not coin and not bare.has_mujoco_plant, "the module without MuJoCo's header has the plant")
message = python_error(lambda: bare.simulate(plant="mujoco"))
check(message is not None and "needs MuJoCo, whose header" in message and "libmujoco-dev" in message,
      "without MuJoCo: %r" % message)
check(bare.simulate(t_final=1)["summary"]["status"] == "ok", "the module without MuJoCo does not run")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("passed")
