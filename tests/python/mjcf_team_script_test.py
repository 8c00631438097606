"""scripts/mjcf_wmr_team.py's rotor inertia and gearbox efficiency (docs/spec-format.md, actuators):
a robot written with rotor_inertia J_r and efficiency η has wheel hinges of armature J_r·G² and
motors whose gain, back-EMF and force range are η times the datasheet line's, so the stall torque
at the wheel is η·G·τs; without them the MJCF is as before (no armature, the line itself); bad
values are refused. The expected numbers are computed here from the script's constants."""

import importlib.util
import os
import xml.etree.ElementTree as ET

import pytest

G, STALL, JR, ETA = 51.0, 0.049, 2.5e-6, 0.9
ARGS = (1, 4.74, 0.114, 0.1, 0.135, 0.0325, G, STALL, 0.0)


@pytest.fixture(scope="module")
def team(source_dir):
    spec = importlib.util.spec_from_file_location("mjcf_wmr_team", os.path.join(source_dir, "scripts",
                                                                                 "mjcf_wmr_team.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def parse(body, motors):
    root = ET.fromstring("<m><worldbody>%s</worldbody><actuator>%s</actuator></m>" % (body, motors))
    joints = [j for j in root.iter("joint") if j.get("name").endswith("_joint")]
    return joints, list(root.iter("general"))


def test_rotor_inertia_and_efficiency(team):
    joints, motors = parse(*team.robot(*ARGS, rotor_inertia=JR, efficiency=ETA))
    assert len(joints) == 2 and len(motors) == 2, "two wheels and two motors"
    for j in joints:
        assert abs(float(j.get("armature")) - JR * G * G) <= 1e-15 * JR * G * G, "armature %s" % j.get("armature")
    for m in motors:
        assert float(m.get("gear")) == G, "the gear stays G: %s" % m.get("gear")
        gain, back_emf = float(m.get("gainprm")), float(m.get("biasprm").split()[2])
        lo, hi = (float(x) for x in m.get("forcerange").split())
        assert abs(gain - ETA * STALL / team.SUPPLY) < 1e-18, "gain %r" % gain
        assert abs(back_emf + ETA * STALL / team.NO_LOAD) < 1e-18, "back-EMF %r" % back_emf
        # At stall (full voltage, at rest) the wheel gets G·gain·Vs = η·G·τs, within the force range.
        assert abs(G * gain * team.SUPPLY - ETA * G * STALL) < 1e-12 and hi == -lo and abs(hi - ETA * STALL) < 1e-12, \
            "stall torque at the wheel: %r, range %r" % (G * gain * team.SUPPLY, (lo, hi))


def test_without_them_the_mjcf_is_as_before(team):
    joints, motors = parse(*team.robot(*ARGS))
    assert all(j.get("armature") is None for j in joints), "an armature without a rotor inertia"
    assert all(abs(float(m.get("gainprm")) - STALL / team.SUPPLY) < 1e-18 for m in motors), "the line changed"


@pytest.mark.parametrize("bad", [dict(rotor_inertia=-1e-6), dict(rotor_inertia=float("nan")), dict(efficiency=0),
                                 dict(efficiency=1.2), dict(efficiency=float("nan"))], ids=repr)
def test_bad_values_refused(team, bad):
    with pytest.raises(SystemExit):
        team.robot(*ARGS, **bad)
