# The row (theta - sin theta) dx + (theta^2 - 1 + cos theta) dy vanishes only at theta = 0:
# theta - sin theta = 0 has no other real root. Relaxed (theta, S, C independent), the row's zero
# set also has the points (1, 1, 0) and (-1, -1, 0), which no angle reaches (sin 1 is not 1):
# points of the relaxation with theta algebraic and nonzero are never points of the true set.
system: transcendental_common_zero
description: Constraint row whose two coefficients, each with theta inside and outside sin/cos, vanish together only at theta = 0.
parameters:
  m:  {value: 1.0, unit: kg, description: mass}
  Ih: {value: 0.1, unit: kg m^2, description: blade inertia}
coordinates:
  s: [x, y]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + Ih/2*dtheta^2
constraints:
  - (theta - sin(theta))*dx + (theta^2 - 1 + cos(theta))*dy
actuation:
  inputs: [u_push, u_turn]
  tau: {x: u_push, theta: u_turn}
bounds:
  theta: [-pi, pi]
