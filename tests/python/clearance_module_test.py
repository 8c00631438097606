#!/usr/bin/env python3
"""The Python module's simulate() on a spec with control.obstacles returns the clearance the command
line adds (generator/python/pcdgen/_clearance.py through `pcdgen clearance`, docs/obstacles.md):
one array per obstacle and summary["clearance"], checked against the distances computed here from
the spec's discs (read with PyYAML) and the run's q; clearance=False leaves them out; a spec without
obstacles gets none.

Environment (tests/python/CMakeLists.txt): PCDGEN, PCDGEN_SOURCE_DIR. Exit 77 (skip) without NumPy,
pybind11 or PyYAML.
"""

import math
import os
import shutil
import sys
import tempfile

try:
    import numpy as np
    import pybind11  # noqa: F401 - pcdgen.compile needs it
    import yaml
except ImportError as e:
    print("SKIP: %s (python3-numpy, python3-pybind11, python3-yaml)" % e)
    sys.exit(77)

import pcdgen

SOURCE = os.environ["PCDGEN_SOURCE_DIR"]
SPEC = os.path.join(SOURCE, "systems", "vertical_coin_obstacles.yaml")
work = tempfile.mkdtemp(prefix="pcdgen-clearance-test-")
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


with open(SPEC) as f:
    obstacles = yaml.safe_load(f)["control"]["obstacles"]
module = pcdgen.compile(SPEC, os.path.join(work, "build"))
names = list(module.coordinate_names)
ix, iy = names.index(obstacles["position"][0]), names.index(obstacles["position"][1])
robot = obstacles["robot_radius"]

run = module.simulate(controller="pbvc", t_final=6)
x, y = run["q"][:, ix], run["q"][:, iy]
least, least_to = math.inf, None
for k, disc in enumerate(obstacles["discs"]):
    name = "clearance_disc%d" % (k + 1)
    check(name in run, "no %s in the run: %s" % (name, sorted(run)))
    if name not in run:
        continue
    # The clearance of the robot's disc to obstacle disc k: centre distance less both radii.
    expected = np.hypot(x - disc["center"][0], y - disc["center"][1]) - disc["radius"] - robot
    ours = run[name]
    check(ours.shape == expected.shape, "%s: shape %s, q's %s" % (name, ours.shape, expected.shape))
    check(np.max(np.abs(ours - expected)) < 1e-12, "%s differs from the distance by %g" % (
        name, np.max(np.abs(ours - expected))))
    block = run["summary"].get("clearance", {}).get("disc%d" % (k + 1), {})
    i = int(np.argmin(expected))
    check(abs(block.get("least", math.nan) - expected[i]) < 1e-12, "%s: least %r, expected %r" % (
        name, block.get("least"), expected[i]))
    check(block.get("t") == run["t"][i], "%s: least at t = %r, expected %r" % (name, block.get("t"), run["t"][i]))
    if expected[i] < least:
        least, least_to = expected[i], "disc%d" % (k + 1)
summary = run["summary"].get("clearance", {})
check(abs(summary.get("least", math.nan) - least) < 1e-12 and summary.get("least_to") == least_to,
      "summary least %r to %r, expected %r to %r" % (summary.get("least"), summary.get("least_to"), least, least_to))
check(summary.get("samples") == len(run["t"]) and summary.get("positive") == (least > 0),
      "summary samples/positive: %r" % summary)
print("clearance over %d samples: least %.4g m to %s" % (len(run["t"]), least, least_to))

plain = module.simulate(controller="pbvc", t_final=1, clearance=False)
check(not any(k.startswith("clearance_") for k in plain) and "clearance" not in plain["summary"],
      "clearance=False still has the clearance")
try:
    module.simulate(t_final=1, clearance="yes")
    check(False, "clearance='yes' accepted")
except ValueError as e:
    check("'clearance' takes True or False" in str(e), "clearance='yes': %s" % e)

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("passed")
