#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the MJCF of a team of differential-drive robots (systems/mjcf/wmr_formation4.xml,
systems/mjcf/wmr_experiment3.xml) from the spec's per-agent parameters, the way systems/mjcf/wmr.xml
is built for one robot (docs/physics.md, "The models"):

  python3 scripts/mjcf_wmr_team.py formation4 > systems/mjcf/wmr_formation4.xml
  python3 scripts/mjcf_wmr_team.py experiment3 > systems/mjcf/wmr_experiment3.xml

Each robot: a chassis on slide x, slide y (the axle's centre), a vertical slide z that lets gravity
load the contacts, hinge yaw (theta), and hinges pitch and roll about the axle's centre so that the
chassis rests on its three contacts: without them the joints would hold it level and MuJoCo's
solver, not the lever arms, would split the weight (measured: about m g/3 on each contact for any
d); with them each wheel carries the static m g a/(2(d + a)) of a caster a = 0.1 m ahead of the
centre of mass, which the specs' traction blocks state; two wheel bodies of mw = 1 g on hinges, spheres of radius
rw; a frictionless caster ball (priority over the floor, condim 1) 0.1 m ahead of the centre of
mass. The chassis carries m − 2 mw at d m / (m − 2 mw) ahead of the axle, with the heading inertia
that makes the whole robot's mass, centre of mass and inertia about it the spec's (m, d, Ic).
The motors: DC motors of gear G (the spec's gear_ratio) whose ctrl is the winding voltage within
the 12 V supply, their back-EMF acting at the wheel hinge's own speed, the torque within ±τs (the
spec's stall_torque: a driver limited to the stall current); pcdgen's loop turns the commanded
torque into the voltage (MujocoPlant::command). MuJoCo's implicit integrator: the back-EMF is a damping G² kt ke/R = 0.016 N m s/rad
(G = 18.75) on a wheel of 5e-7 kg m², a rate of 3e4 /s that semi-implicit Euler at 1 ms turns into
a ±1000 rad/s chatter (measured); the implicit one integrates the actuator's velocity term stably.
A team's optional "rotor_inertia" J_r [kg m²] (the spec's actuator key of that name) becomes the
wheel hinge's armature J_r·G², the reflected inertia pcdgen's model adds along the wheel's speed;
its optional "efficiency" η (the spec's gear_efficiency) scales the motor's gain, back-EMF and
force range by η, i.e. a gear of η·G for the torque while the hinge still turns the motor at G
(MuJoCo's one gear would scale the back-EMF's speed too). Neither is set for the committed teams:
the Pololu 37D datasheet gives no rotor inertia, and its geared stall torque gives η ≈ 0.91 for
the 18.75:1 gearbox only, not the experiment's 18:1 and 51:1 ones. Robots do not collide with one another
(contype 2, conaffinity 1 against the floor's 1, 2): the controllers do not avoid collisions and the
paper's robots are points."""
import sys

MW = 0.001  # wheel mass [kg]
# The Pololu 37D 12 V motor (datasheet "37D Metal Gearmotors" rev. 1.2, item 4750; docs/physics.md):
# supply 12 V, no-load speed 10 000 rpm, stall current 5.5 A; the stall torque 0.049 N m is "stall".
SUPPLY, NO_LOAD = 12.0, 1047.0
TEAMS = {
    # systems/wmr_formation4.yaml: agents.parameters and the Pololu 37D actuators (G = 18.75)
    "formation4": {
        "m": [1, 2, 0.5, 1.1], "Ic": [0.1, 0.4, 0.075, 0.2], "d": [0.1, 0.25, 0.12, 0.075],
        "c": [0.1] * 4, "rw": 0.0325, "G": [18.75] * 4, "stall": 0.049,
        "source": "systems/wmr_formation4.yaml", "timestep": "0.001",
    },
    # systems/wmr_experiment3.yaml: the large robot (51:1) and two small ones (18:1)
    "experiment3": {
        "m": [4.74, 3.48, 3.48], "Ic": [0.114, 0.0332, 0.0332], "d": [0.100, 0.055, 0.055],
        "c": [0.135, 0.100, 0.100], "rw": 0.0325, "G": [51, 18, 18], "stall": 0.049,
        "source": "systems/wmr_experiment3.yaml",
        "timestep": "0.0010416666666666667",  # 1/960 s: 4 steps per 240 Hz control sample
    },
}


def robot(i, m, Ic, d, c, rw, G, stall, x0, rotor_inertia=0.0, efficiency=1.0):
    mc = m - 2 * MW
    xc = d * m / mc
    wheel_axle = MW * rw * rw / 2    # a thin disk about its axle
    wheel_diam = MW * rw * rw / 4    # and about a diameter (the vertical)
    izz = Ic - mc * (xc - d) ** 2 - 2 * (wheel_diam + MW * (d * d + c * c))
    if izz <= 0:
        raise SystemExit(f"robot {i}: Ic = {Ic} is too small for its wheels")
    caster = d + 0.1
    r = f"r{i}"
    body = f"""    <body name="{r}_chassis" pos="{x0:g} 0 {rw:g}">
      <joint name="{r}_x" type="slide" axis="1 0 0"/>
      <joint name="{r}_y" type="slide" axis="0 1 0"/>
      <joint name="{r}_z" type="slide" axis="0 0 1"/>
      <joint name="{r}_yaw" type="hinge" axis="0 0 1"/>
      <joint name="{r}_pitch" type="hinge" axis="0 1 0"/>
      <joint name="{r}_roll" type="hinge" axis="1 0 0"/>
      <inertial pos="{xc:.17g} 0 0" mass="{mc:.17g}" diaginertia="{izz:.17g} {izz:.17g} {izz:.17g}"/>
      <geom name="{r}_caster" type="sphere" size="0.01" pos="{caster:.17g} 0 {-(rw - 0.01):.17g}" friction="0 0 0"
            condim="1" priority="1" mass="0" contype="2" conaffinity="1"/>
"""
    if not rotor_inertia >= 0 or not 0 < efficiency <= 1:  # NaN fails both
        raise SystemExit(f"robot {i}: rotor_inertia {rotor_inertia} < 0 or efficiency {efficiency} not in (0, 1]")
    # The rotor's reflected inertia on the wheel hinge (absent when there is none: the MJCF as before).
    armature = f' armature="{rotor_inertia * G * G:.17g}"' if rotor_inertia > 0 else ""
    for side, y in (("right", -c), ("left", c)):
        body += f"""      <body name="{r}_wheel_{side}" pos="0 {y:g} 0">
        <joint name="{r}_wheel_{side}_joint" type="hinge" axis="0 1 0"{armature}/>
        <inertial pos="0 0 0" mass="{MW:g}" diaginertia="{wheel_diam:.17g} {wheel_axle:.17g} {wheel_diam:.17g}"/>
        <geom name="{r}_wheel_{side}_tyre" type="sphere" size="{rw:g}" friction="0.8 0 0" condim="3" mass="0"
              contype="2" conaffinity="1"/>
      </body>
"""
    body += "    </body>\n"
    # The DC motor: ctrl the winding voltage V within the supply, motor torque
    # kt (V − ke ω_m)/R = (τs/Vs) V − (τs/ω0) ω_m at the motor speed ω_m = G ω of the wheel's own
    # hinge (so a wheel that slips still meets its back-EMF), within the current limit (Is: ±τs).
    # The gearbox's efficiency η scales every motor torque at the wheel (η = 1: the line as it is).
    gain, back_emf, limit = efficiency * stall / SUPPLY, -efficiency * stall / NO_LOAD, efficiency * stall
    motors = "".join(
        f'    <general name="{r}_{side}_motor" joint="{r}_wheel_{side}_joint" gear="{G:g}" gaintype="fixed"\n'
        f'             gainprm="{gain:.17g}" biastype="affine" biasprm="0 0 {back_emf:.17g}"\n'
        f'             ctrlrange="{-SUPPLY:g} {SUPPLY:g}" forcerange="{-limit:g} {limit:g}"/>\n'
        for side in ("right", "left"))
    return body, motors


def main():
    if len(sys.argv) != 2 or sys.argv[1] not in TEAMS:
        raise SystemExit("usage: mjcf_wmr_team.py " + "|".join(TEAMS))
    name = sys.argv[1]
    t = TEAMS[name]
    bodies, motors = "", ""
    for i in range(len(t["m"])):
        b, a = robot(i + 1, t["m"][i], t["Ic"][i], t["d"][i], t["c"][i], t["rw"], t["G"][i], t["stall"], 0.0,
                     t.get("rotor_inertia", 0.0), t.get("efficiency", 1.0))
        bodies += b
        motors += a
    print(f"""<!-- SPDX-License-Identifier: MIT
     The robots of {t["source"]} for pcdgen's MuJoCo plant (docs/physics.md), written by
     scripts/mjcf_wmr_team.py {name} (do not edit: rerun it). Robot i is agent i: its chassis r<i>_chassis on
     slides r<i>_x, r<i>_y (the axle's centre), r<i>_z (gravity loads the contacts), hinge r<i>_yaw, and
     hinges r<i>_pitch, r<i>_roll (the chassis rests on its three contacts: each wheel carries the static
     m g a/(2(d + a)) of the caster a = 0.1 m ahead of the centre of mass, as the spec's traction block says);
     wheels of 1 g (spheres of radius rw, mu = 0.8, condim 3) on hinges driven by DC motors of the spec's
     gear (ctrl the voltage within 12 V, back-EMF at the hinge's speed, torque within the stall
     torque: the Pololu 37D's line, docs/physics.md); a frictionless caster 0.1 m ahead of the centre of
     mass. The chassis' mass, centre and heading inertia make each robot's m, d and Ic the spec's; the
     wheels' spin energy is the one term the spec's massless wheels lack. Robots do not collide with
     each other. Every chassis starts at the origin (the slides measure from there): the simulator
     writes the spec's q0. -->
<mujoco model="{name}">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{t["timestep"]}" integrator="implicit" cone="elliptic" impratio="10" gravity="0 0 -9.81">
    <flag energy="enable"/>
  </option>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1" friction="0.8 0 0" condim="3" contype="1" conaffinity="2"/>
{bodies}  </worldbody>
  <actuator>
{motors}  </actuator>
</mujoco>""")


if __name__ == "__main__":
    main()
