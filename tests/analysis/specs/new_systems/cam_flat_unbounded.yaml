# A follower driven through a cam of profile slope (u^2 - 1)^5 in an unbounded, non-angle cam
# coordinate u (no bounds entry): dy = (u^2 - 1)^5 dx. The slope is flat to order 4 at u = -1 and
# u = 1, so the Lemma 3 / Chow span loses rank there at every order pcdgen computes.
system: cam_flat_unbounded
description: Cam follower with a fifth-order-flat slope at u = +-1, unbounded shape coordinate.
parameters:
  m: {value: 0.8, unit: kg, description: follower mass}
  J: {value: 0.1, unit: kg m^2, description: cam inertia}
coordinates:
  s: [x, y]
  r: [u]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*du^2
constraints:
  - dy - (u^2 - 1)^5*dx
actuation:
  inputs: [u_push, u_cam]
  tau: {x: u_push, u: u_cam}
