# The vertical coin of systems/vertical_coin.yaml with tight actuators: the closed-loop test of
# actuation.actuators (tests/generated_code/actuated_closed_loop_test.cpp).
system: vertical_coin_actuated
description: Vertical coin rolling without slipping on a plane (Lee & Lui 2017, Sec. V-B).
parameters:
  m:   {value: 2.0, unit: kg, description: mass}
  J:   {value: 1.5, unit: kg m^2, description: rolling moment of inertia}
  Ih:  {value: 0.2, unit: kg m^2, description: heading moment of inertia (the paper's I)}
  rho: {value: 1.0, unit: m, description: rolling radius (the paper's r)}
coordinates:
  s: [x, y, phi]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2
constraints:
  - dx - rho*cos(theta)*dphi
  - dy - rho*sin(theta)*dphi
actuation:
  inputs: [u_roll, u_steer]
  tau: {phi: u_roll, theta: u_steer}
  actuators:
    # G·τs = 12 N m at rest, clipped to 8; the driving torque falls to 0 at |dphi| = ω0/G = 2 rad/s.
    u_roll: {torque_limit: 8, gear_ratio: 10, stall_torque: 1.2, no_load_speed: 20, lag: 0.02, delay: 2}
    u_steer: {torque_limit: 3, lag: 0.01, delay: 1}
bounds:
  theta: [-pi, pi]
control:
  target: {x: 0, y: 0, phi: 0, theta: pi/3}
  potential: ks/2*(x^2 + y^2 + phi^2)
  gains: {ks: 50, bs: 10, kp: 80, kd: 24, w: 4}   # ks from the paper; the rest chosen (docs/results.md)
  pbvc:
    target: {theta: pi/4}
    profile: {theta: w*t}
    stop: {kappa: 1e-3, phi: 0.1}
  pbsc:
    switching: [{theta: 0}, {theta: pi/2}, {theta: pi}]
    delta_m: 0.5      # switch within 0.5 of the current manifold G_sigma ...
    eps_v: 0.3        # ... with |nu_s| <= 0.3 ...
    eps_r: 0.1        # ... and theta within 0.1 rad of theta_sigma
    stop: {kappa: 1e-3, phi: 0.1}
simulation: {q0: {x: 1, y: -1, phi: 0.5, theta: 0}, dq0: zero, t_final: 10, dt: 1e-3, control_rate: 100}
