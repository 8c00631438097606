<!-- SPDX-License-Identifier: MIT
     The robots of systems/wmr_experiment3.yaml for pcdgen's MuJoCo plant (docs/physics.md), written by
     scripts/mjcf_wmr_team.py experiment3 (do not edit: rerun it). Robot i is agent i: its chassis r<i>_chassis on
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
<mujoco model="experiment3">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0010416666666666667" integrator="implicit" cone="elliptic" impratio="10" gravity="0 0 -9.81">
    <flag energy="enable"/>
  </option>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1" friction="0.8 0 0" condim="3" contype="1" conaffinity="2"/>
    <body name="r1_chassis" pos="0 0 0.0325">
      <joint name="r1_x" type="slide" axis="1 0 0"/>
      <joint name="r1_y" type="slide" axis="0 1 0"/>
      <joint name="r1_z" type="slide" axis="0 0 1"/>
      <joint name="r1_yaw" type="hinge" axis="0 0 1"/>
      <joint name="r1_pitch" type="hinge" axis="0 1 0"/>
      <joint name="r1_roll" type="hinge" axis="1 0 0"/>
      <inertial pos="0.10004221190375685 0 0" mass="4.7380000000000004" diaginertia="0.11394301343261926 0.11394301343261926 0.11394301343261926"/>
      <geom name="r1_caster" type="sphere" size="0.01" pos="0.20000000000000001 0 -0.022499999999999999" friction="0 0 0"
            condim="1" priority="1" mass="0" contype="2" conaffinity="1"/>
      <body name="r1_wheel_right" pos="0 -0.135 0">
        <joint name="r1_wheel_right_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.001" diaginertia="2.6406250000000007e-07 5.2812500000000013e-07 2.6406250000000007e-07"/>
        <geom name="r1_wheel_right_tyre" type="sphere" size="0.0325" friction="0.8 0 0" condim="3" mass="0"
              contype="2" conaffinity="1"/>
      </body>
      <body name="r1_wheel_left" pos="0 0.135 0">
        <joint name="r1_wheel_left_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.001" diaginertia="2.6406250000000007e-07 5.2812500000000013e-07 2.6406250000000007e-07"/>
        <geom name="r1_wheel_left_tyre" type="sphere" size="0.0325" friction="0.8 0 0" condim="3" mass="0"
              contype="2" conaffinity="1"/>
      </body>
    </body>
    <body name="r2_chassis" pos="0 0 0.0325">
      <joint name="r2_x" type="slide" axis="1 0 0"/>
      <joint name="r2_y" type="slide" axis="0 1 0"/>
      <joint name="r2_z" type="slide" axis="0 0 1"/>
      <joint name="r2_yaw" type="hinge" axis="0 0 1"/>
      <joint name="r2_pitch" type="hinge" axis="0 1 0"/>
      <joint name="r2_roll" type="hinge" axis="1 0 0"/>
      <inertial pos="0.055031627372052895 0 0" mass="3.4780000000000002" diaginertia="0.033173418395989071 0.033173418395989071 0.033173418395989071"/>
      <geom name="r2_caster" type="sphere" size="0.01" pos="0.155 0 -0.022499999999999999" friction="0 0 0"
            condim="1" priority="1" mass="0" contype="2" conaffinity="1"/>
      <body name="r2_wheel_right" pos="0 -0.1 0">
        <joint name="r2_wheel_right_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.001" diaginertia="2.6406250000000007e-07 5.2812500000000013e-07 2.6406250000000007e-07"/>
        <geom name="r2_wheel_right_tyre" type="sphere" size="0.0325" friction="0.8 0 0" condim="3" mass="0"
              contype="2" conaffinity="1"/>
      </body>
      <body name="r2_wheel_left" pos="0 0.1 0">
        <joint name="r2_wheel_left_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.001" diaginertia="2.6406250000000007e-07 5.2812500000000013e-07 2.6406250000000007e-07"/>
        <geom name="r2_wheel_left_tyre" type="sphere" size="0.0325" friction="0.8 0 0" condim="3" mass="0"
              contype="2" conaffinity="1"/>
      </body>
    </body>
    <body name="r3_chassis" pos="0 0 0.0325">
      <joint name="r3_x" type="slide" axis="1 0 0"/>
      <joint name="r3_y" type="slide" axis="0 1 0"/>
      <joint name="r3_z" type="slide" axis="0 0 1"/>
      <joint name="r3_yaw" type="hinge" axis="0 0 1"/>
      <joint name="r3_pitch" type="hinge" axis="0 1 0"/>
      <joint name="r3_roll" type="hinge" axis="1 0 0"/>
      <inertial pos="0.055031627372052895 0 0" mass="3.4780000000000002" diaginertia="0.033173418395989071 0.033173418395989071 0.033173418395989071"/>
      <geom name="r3_caster" type="sphere" size="0.01" pos="0.155 0 -0.022499999999999999" friction="0 0 0"
            condim="1" priority="1" mass="0" contype="2" conaffinity="1"/>
      <body name="r3_wheel_right" pos="0 -0.1 0">
        <joint name="r3_wheel_right_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.001" diaginertia="2.6406250000000007e-07 5.2812500000000013e-07 2.6406250000000007e-07"/>
        <geom name="r3_wheel_right_tyre" type="sphere" size="0.0325" friction="0.8 0 0" condim="3" mass="0"
              contype="2" conaffinity="1"/>
      </body>
      <body name="r3_wheel_left" pos="0 0.1 0">
        <joint name="r3_wheel_left_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.001" diaginertia="2.6406250000000007e-07 5.2812500000000013e-07 2.6406250000000007e-07"/>
        <geom name="r3_wheel_left_tyre" type="sphere" size="0.0325" friction="0.8 0 0" condim="3" mass="0"
              contype="2" conaffinity="1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <general name="r1_right_motor" joint="r1_wheel_right_joint" gear="51" gaintype="fixed"
             gainprm="0.0040833333333333338" biastype="affine" biasprm="0 0 -4.6800382043935054e-05"
             ctrlrange="-12 12" forcerange="-0.049 0.049"/>
    <general name="r1_left_motor" joint="r1_wheel_left_joint" gear="51" gaintype="fixed"
             gainprm="0.0040833333333333338" biastype="affine" biasprm="0 0 -4.6800382043935054e-05"
             ctrlrange="-12 12" forcerange="-0.049 0.049"/>
    <general name="r2_right_motor" joint="r2_wheel_right_joint" gear="18" gaintype="fixed"
             gainprm="0.0040833333333333338" biastype="affine" biasprm="0 0 -4.6800382043935054e-05"
             ctrlrange="-12 12" forcerange="-0.049 0.049"/>
    <general name="r2_left_motor" joint="r2_wheel_left_joint" gear="18" gaintype="fixed"
             gainprm="0.0040833333333333338" biastype="affine" biasprm="0 0 -4.6800382043935054e-05"
             ctrlrange="-12 12" forcerange="-0.049 0.049"/>
    <general name="r3_right_motor" joint="r3_wheel_right_joint" gear="18" gaintype="fixed"
             gainprm="0.0040833333333333338" biastype="affine" biasprm="0 0 -4.6800382043935054e-05"
             ctrlrange="-12 12" forcerange="-0.049 0.049"/>
    <general name="r3_left_motor" joint="r3_wheel_left_joint" gear="18" gaintype="fixed"
             gainprm="0.0040833333333333338" biastype="affine" biasprm="0 0 -4.6800382043935054e-05"
             ctrlrange="-12 12" forcerange="-0.049 0.049"/>
  </actuator>
</mujoco>
