# A blade whose grip is theta - 2 sin(theta): the row (theta - 2 sin theta)(dx + dy) vanishes where
# theta = 2 sin theta, i.e. theta = 0 and theta = +-1.895494267... (theta inside and outside sin).
system: transcendental_root
description: Constraint row vanishing where theta = 2 sin(theta) (a coordinate inside and outside sin).
parameters:
  m:  {value: 1.0, unit: kg, description: mass}
  Ih: {value: 0.1, unit: kg m^2, description: blade inertia}
coordinates:
  s: [x, y]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + Ih/2*dtheta^2
constraints:
  - (theta - 2*sin(theta))*(dx + dy)
actuation:
  inputs: [u_push, u_turn]
  tau: {x: u_push, theta: u_turn}
bounds:
  theta: [-pi, pi]
