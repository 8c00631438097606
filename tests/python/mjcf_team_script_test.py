#!/usr/bin/env python3
"""scripts/mjcf_wmr_team.py's rotor inertia and gearbox efficiency (docs/spec-format.md, actuators):
a robot written with rotor_inertia J_r and efficiency η has wheel hinges of armature J_r·G² and
motors whose gain, back-EMF and force range are η times the datasheet line's, so the stall torque
at the wheel is η·G·τs; without them the MJCF is as before (no armature, the line itself); bad
values are refused. The expected numbers are computed here from the script's constants."""

import importlib.util
import os
import sys
import xml.etree.ElementTree as ET

SOURCE = os.environ["PCDGEN_SOURCE_DIR"]
spec = importlib.util.spec_from_file_location("mjcf_wmr_team", os.path.join(SOURCE, "scripts", "mjcf_wmr_team.py"))
team = importlib.util.module_from_spec(spec)
spec.loader.exec_module(team)
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def parse(body, motors):
    root = ET.fromstring("<m><worldbody>%s</worldbody><actuator>%s</actuator></m>" % (body, motors))
    joints = [j for j in root.iter("joint") if j.get("name").endswith("_joint")]
    return joints, list(root.iter("general"))


G, stall, Jr, eta = 51.0, 0.049, 2.5e-6, 0.9
args = (1, 4.74, 0.114, 0.1, 0.135, 0.0325, G, stall, 0.0)
joints, motors = parse(*team.robot(*args, rotor_inertia=Jr, efficiency=eta))
check(len(joints) == 2 and len(motors) == 2, "two wheels and two motors")
for j in joints:
    check(abs(float(j.get("armature")) - Jr * G * G) <= 1e-15 * Jr * G * G, "armature %s" % j.get("armature"))
for m in motors:
    check(float(m.get("gear")) == G, "the gear stays G: %s" % m.get("gear"))
    gain, back_emf = float(m.get("gainprm")), float(m.get("biasprm").split()[2])
    lo, hi = (float(x) for x in m.get("forcerange").split())
    check(abs(gain - eta * stall / team.SUPPLY) < 1e-18, "gain %r" % gain)
    check(abs(back_emf + eta * stall / team.NO_LOAD) < 1e-18, "back-EMF %r" % back_emf)
    # At stall (full voltage, at rest) the wheel gets G·gain·Vs = η·G·τs, within the force range.
    check(abs(G * gain * team.SUPPLY - eta * G * stall) < 1e-12 and hi == -lo and abs(hi - eta * stall) < 1e-12,
          "stall torque at the wheel: %r, range %r" % (G * gain * team.SUPPLY, (lo, hi)))

joints, motors = parse(*team.robot(*args))
check(all(j.get("armature") is None for j in joints), "an armature without a rotor inertia")
check(all(abs(float(m.get("gainprm")) - stall / team.SUPPLY) < 1e-18 for m in motors), "the line changed")
for bad in [dict(rotor_inertia=-1e-6), dict(rotor_inertia=float("nan")), dict(efficiency=0), dict(efficiency=1.2), dict(efficiency=float("nan"))]:
    try:
        team.robot(*args, **bad)
        check(False, "accepted %r" % bad)
    except SystemExit:
        pass

if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("passed")
