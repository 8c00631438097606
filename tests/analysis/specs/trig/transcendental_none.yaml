# The row (theta + 2 + sin theta)(dx + dy): theta + 2 + sin theta is increasing (derivative
# 1 + cos theta >= 0) and positive at theta = -1 (1 - sin 1 > 0), so it has no zero in the bounds
# [-1, 3]; its one real zero, near -2.554, lies outside them.
system: transcendental_none
description: Constraint row whose factor theta + 2 + sin(theta) has no zero inside the bounds.
parameters:
  m:  {value: 1.0, unit: kg, description: mass}
  Ih: {value: 0.1, unit: kg m^2, description: blade inertia}
coordinates:
  s: [x, y]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + Ih/2*dtheta^2
constraints:
  - (theta + 2 + sin(theta))*(dx + dy)
actuation:
  inputs: [u_push, u_turn]
  tau: {x: u_push, theta: u_turn}
bounds:
  theta: [-1, 3]
