# A planar point whose velocity must be orthogonal to the shape vector (r1, r2):
# r1 dx + r2 dy = 0. The maximal minors are r1 and r2 only: the row loses rank at the isolated
# point r1 = r2 = 0 (their gcd is 1).
system: radial_row_2d
description: Velocity orthogonal to a 2-D shape vector; constraint rank drop at the isolated point r = 0.
parameters:
  m: {value: 1.0, unit: kg, description: mass}
  J: {value: 0.2, unit: kg m^2, description: inertia of each shape axis}
coordinates:
  s: [x, y]
  r: [r1, r2]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*(dr1^2 + dr2^2)
constraints:
  - r1*dx + r2*dy
actuation:
  inputs: [u1, u2, u3]
  tau: {x: u1, r1: u2, r2: u3}
bounds:
  r1: [-1, 1]
  r2: [-1, 1]
