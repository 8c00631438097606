<!-- SPDX-License-Identifier: MIT
     The differential-drive robot of systems/wmr.yaml for pcdgen's MuJoCo plant (docs/physics.md).
     The spec's robot (m = 1 kg, Ic = 0.1 kg m² about the centre of mass, which lies d = 0.1 m ahead
     of the axle's centre; wheels c = 0.1 m either side, radius rw = 0.0325 m) with wheels that
     have a mass, mw = 0.001 kg each (a thin disk: ½ mw rw² about the axle), so the chassis carries
     the rest: mass m − 2 mw = 0.998 kg, its centre at d m / (m − 2 mw) = 0.1002 m, its inertia about
     the vertical Ic − (m − 2mw)(xc − d)² − 2 (¼ mw rw² + mw (d² + c²)), so that the whole robot's
     mass, centre of mass and heading inertia are the spec's. The wheels' spin energy ½ (½ mw rw²) ω²
     is the one term the spec's model lacks (its wheels are massless): the test adds it; it is
     below 0.5 % of T at any speed (Iw/rw² = 5e-4 kg against m = 1 kg).
     Joints: slide x, slide y (the axle centre), a vertical slide z that only lets gravity load the
     contacts, hinge yaw (theta), hinges pitch and roll about the axle centre, and a hinge per wheel
     driven by a motor. Pitch and roll let the chassis rest on its three contacts, so the lever arms
     split the weight: each wheel carries m g a/(2(d + a)) = 2.45 N of a caster a = 0.1 m ahead of the
     centre of mass, the spec's traction block's N (without them the joints hold the chassis level and
     MuJoCo's solver splits the weight, about m g/3 per contact).
     The wheels roll on the floor by friction (condim 3: sliding friction, so no side slip unless
     it saturates); the caster ball has priority over the floor and condim 1: frictionless. -->
<mujoco model="wmr">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10" gravity="0 0 -9.81">
    <flag energy="enable"/>
  </option>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1" friction="0.8 0 0" condim="3"/>
    <body name="chassis" pos="0 0 0.0325">
      <joint name="base_x" type="slide" axis="1 0 0"/>
      <joint name="base_y" type="slide" axis="0 1 0"/>
      <joint name="base_z" type="slide" axis="0 0 1"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1"/>
      <joint name="base_pitch" type="hinge" axis="0 1 0"/>
      <joint name="base_roll" type="hinge" axis="1 0 0"/>
      <inertial pos="0.10020040080160321 0 0" mass="0.998"
                diaginertia="0.0999594317948397 0.0999594317948397 0.0999594317948397"/>
      <geom name="caster" type="sphere" size="0.01" pos="0.2 0 -0.0225" friction="0 0 0" condim="1" priority="1"
            mass="0"/>
      <body name="wheel_right" pos="0 -0.1 0">
        <joint name="wheel_right_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.001" diaginertia="2.640625e-07 5.28125e-07 2.640625e-07"/>
        <geom name="wheel_right_tyre" type="sphere" size="0.0325" friction="0.8 0 0" condim="3" mass="0"/>
      </body>
      <body name="wheel_left" pos="0 0.1 0">
        <joint name="wheel_left_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.001" diaginertia="2.640625e-07 5.28125e-07 2.640625e-07"/>
        <geom name="wheel_left_tyre" type="sphere" size="0.0325" friction="0.8 0 0" condim="3" mass="0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="right_motor" joint="wheel_right_joint" gear="1"/>
    <motor name="left_motor" joint="wheel_left_joint" gear="1"/>
  </actuator>
</mujoco>
