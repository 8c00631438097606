# Knife edge on a plane whose blade slope is set by a two-axis shape mechanism (r1, r2):
# dy = (r1^2 + r2^2)^3 dx. The slope is flat to order 5 at r = 0, so the Lemma 3 / Chow span
# loses rank at the isolated point r1 = r2 = 0 at every order pcdgen computes.
system: flat_knife_isolated
description: Knife edge with a shape-controlled, sixth-order-flat blade slope (isolated rank drop at r = 0).
parameters:
  m: {value: 2.0, unit: kg, description: mass of the carriage}
  J: {value: 0.3, unit: kg m^2, description: inertia of each shape axis}
coordinates:
  s: [x, y]
  r: [r1, r2]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*(dr1^2 + dr2^2)
constraints:
  - dy - (r1^2 + r2^2)^3*dx
actuation:
  inputs: [u1, u2, u3]
  tau: {x: u1, r1: u2, r2: u3}
bounds:
  r1: [-1, 1]
  r2: [-1, 1]
