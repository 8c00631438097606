<!-- SPDX-License-Identifier: MIT
     The hopping robot in flight of systems/hopping_robot.yaml for pcdgen's MuJoCo plant
     (docs/physics.md): no gravity, the hip at the origin. The body turns on hinge theta_b with the
     spec's Ib = 0.5 kg m² about the hip axis; the leg turns on hinge theta_l about the same axis
     and extends on slide l along itself, carrying the leg's mass ml = 1 kg at distance l (a point
     mass: its own inertia 1e-9 kg m², below what MuJoCo requires to be positive, is the one term
     the spec lacks). Both hinges hang from the world at the hip, and the hip actuator drives the
     tendon theta_b − theta_l: generalized forces (+u, −u), as the spec's tau, whose sum about the
     hip is zero, so nothing but the dynamics keeps the angular momentum Ib θ̇b + ml l² θ̇l: the
     spec's constraint. RK4, because MuJoCo's semi-implicit Euler does not conserve it (the leg's
     momentum ml l² θ̇l would drift at O(h) while l changes). -->
<mujoco model="hopping_robot">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 0">
    <flag energy="enable" contact="disable"/>
  </option>
  <worldbody>
    <body name="torso">
      <joint name="body_angle" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.3 0.3 0.5"/>
    </body>
    <body name="leg">
      <joint name="leg_angle" type="hinge" axis="0 0 1"/>
      <joint name="leg_length" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1e-9 1e-9 1e-9"/>
    </body>
  </worldbody>
  <tendon>
    <fixed name="hip">
      <joint joint="body_angle" coef="1"/>
      <joint joint="leg_angle" coef="-1"/>
    </fixed>
  </tendon>
  <actuator>
    <motor name="hip_motor" tendon="hip" gear="1"/>
    <motor name="leg_motor" joint="leg_length" gear="1"/>
  </actuator>
</mujoco>
