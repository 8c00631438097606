# The emit stage's golden system (tests/emit/emitted_files_golden_test.cpp): the vertical coin of
# systems/vertical_coin.yaml with actuator dynamics, sampled control and every PBSC threshold
# given, so that emission runs no optimiser (pbsc.separation is given) and its text depends on
# the generator and the templates only.
system: golden_coin
description: Vertical coin, the emit stage's golden system.
parameters:
  m:   {value: 2.0, unit: kg, description: mass}
  J:   {value: 1.5, unit: kg m^2, description: rolling moment of inertia}
  Ih:  {value: 0.2, unit: kg m^2, description: heading moment of inertia}
  rho: {value: 1.0, unit: m, description: rolling radius}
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
    u_roll: {torque_limit: 8, gear_ratio: 10, stall_torque: 1.2, no_load_speed: 20, lag: 0.02, delay: 2}
    u_steer: {torque_limit: 3}
bounds:
  theta: [-pi, pi]
control:
  target: {x: 0, y: 0, phi: 0, theta: pi/3}
  potential: ks/2*(x^2 + y^2 + phi^2)
  gains: {ks: 10, bs: 10, kp: 5, kd: 2.4, w: 2}
  pbvc:
    target: {theta: pi/4}
    profile: {theta: w*t}
    stop: {kappa: 1e-3, phi: 0.1}
  pbsc:
    switching: [{theta: 0}, {theta: pi/2}, {theta: pi}]
    separation: 0.5
    eps_r: 0.1
    stop: {kappa: 1e-3, phi: 0.1}
simulation: {q0: {x: 1, y: -1, phi: 0.5, theta: 0}, dq0: zero, t_final: 10, dt: 1e-3, control_rate: 100}
