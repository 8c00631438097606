# A follower driven by a cam angle theta with slope (1 - cos theta)^3: dy = (1 - cos theta)^3 dx.
# The slope is flat to order 5 at theta = 0; the minors of every order are trig polynomials whose
# only common zero in [-pi, pi] is theta = 0 (sin theta is a factor of the first-order minor, but
# theta = +-pi is not a common zero).
system: cam_flat_trig
description: Cam follower with a sixth-order-flat slope at theta = 0 (trig common zero persisting at every order).
parameters:
  m: {value: 1.2, unit: kg, description: follower mass}
  Ih: {value: 0.05, unit: kg m^2, description: cam inertia}
coordinates:
  s: [x, y]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + Ih/2*dtheta^2
constraints:
  - dy - (1 - cos(theta))^3*dx
actuation:
  inputs: [u_push, u_cam]
  tau: {x: u_push, theta: u_cam}
bounds:
  theta: [-pi, pi]
