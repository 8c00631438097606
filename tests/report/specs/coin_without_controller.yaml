# For tests/report/report_format_keys_test.cpp: the vertical coin with a PBSC switching set but
# without the gains kp and kd of eq. 24-25, so no controller can be derived: the report's
# controllability.design is {evaluated: false, reason}.
system: coin_without_controller
description: Vertical coin whose control block lacks kp and kd.
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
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
bounds:
  theta: [-pi, pi]
control:
  target: {x: 0, y: 0, phi: 0, theta: pi/3}
  potential: ks/2*(x^2 + y^2 + phi^2)
  gains: {ks: 10, bs: 10}
  pbsc:
    switching: [{theta: 0}, {theta: pi/2}, {theta: pi}]
