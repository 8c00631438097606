<!-- SPDX-License-Identifier: MIT
     The vertical coin of systems/vertical_coin.yaml for pcdgen's MuJoCo plant (docs/physics.md):
     one body with the spec's mass m = 2 kg and radius rho = 1 m. The spec's inertias (rolling
     J = 1.5 kg m² about the axle, heading Ih = 0.2 kg m² about the vertical) violate the triangle
     inequality of a single rigid body (a disk has J = 2 Ih), so the body's inertia is 0.2 kg m²
     about every axis (heading Ih, unchanged by rolling) and the roll hinge's armature adds the
     remaining 1.3 kg m² of J: a rotor on the axle, which MuJoCo adds to the joint-space inertia. Joints: slide x, slide y (the spec's x, y), a vertical
     slide z that only lets gravity press the coin on the floor (its normal force is m g), hinge
     yaw (theta), hinge roll (phi, about the axle). No tilt joint keeps it upright. Nothing enforces
     rolling without slipping but the contact's friction (condim 3: sliding only, no torsional
     friction, as the coin's model has no spin resistance); the contact is the lowest point of a
     sphere of radius rho, which is where a vertical disk of radius rho touches the floor. -->
<mujoco model="vertical_coin">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10" gravity="0 0 -9.81">
    <flag energy="enable"/>
  </option>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1" friction="0.8 0 0" condim="3"/>
    <body name="coin" pos="0 0 1">
      <joint name="coin_x" type="slide" axis="1 0 0" damping="0"/>
      <joint name="coin_y" type="slide" axis="0 1 0"/>
      <joint name="coin_z" type="slide" axis="0 0 1"/>
      <joint name="coin_yaw" type="hinge" axis="0 0 1"/>
      <joint name="coin_roll" type="hinge" axis="0 1 0" armature="1.3"/>
      <inertial pos="0 0 0" mass="2" diaginertia="0.2 0.2 0.2"/>
      <geom name="rim" type="sphere" size="1" friction="0.8 0 0" condim="3"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="roll_motor" joint="coin_roll" gear="1" ctrlrange="-20 20"/>
    <motor name="steer_motor" joint="coin_yaw" gear="1" ctrlrange="-20 20"/>
  </actuator>
</mujoco>
