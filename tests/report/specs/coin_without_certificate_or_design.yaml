# For tests/report/report_format_keys_test.cpp: a coin whose report carries the `reason` keys of
# what could not be done. θ also appears outside sin/cos (exp(θ/10)), so no rank certificate is
# possible at a rational point; the navigation potential is 0, so no switching set is designed
# and no separation computed.
system: coin_without_certificate_or_design
description: Vertical coin with an exponential rolling term and no navigation potential.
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
  - dy - rho*sin(theta)*exp(theta/10)*dphi
actuation:
  inputs: [u_roll, u_steer]
  tau: {phi: u_roll, theta: u_steer}
bounds:
  theta: [-pi, pi]
control:
  target: {x: 0, y: 0, phi: 0, theta: pi/3}
  potential: "0"
  gains: {bs: 10, kp: 5, kd: 2.4}
  pbsc:
    switching: [{theta: 0}, {theta: pi/2}, {theta: pi}]
