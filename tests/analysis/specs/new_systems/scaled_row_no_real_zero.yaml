# A sliding plate whose no-slip row carries the everywhere-positive factor (1 + r1^2 + r2^2):
# (1 + r1^2 + r2^2)*(dx + 3/7*r1*dy) = 0. The common factor of the minors has no real zero,
# so the constraint never loses rank.
system: scaled_row_no_real_zero
description: Plate with a shape-dependent skid direction; the row is scaled by a factor with no real zero.
parameters:
  m: {value: 1.0, unit: kg, description: plate mass}
  J: {value: 0.05, unit: kg m^2, description: inertia of each shape axis}
coordinates:
  s: [x, y]
  r: [r1, r2]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*(dr1^2 + dr2^2) + J/4*dr1*dr2
constraints:
  - (1 + r1^2 + r2^2)*(dx + 3/7*r1*dy)
actuation:
  inputs: [u1, u2, u3]
  tau: {y: u1, r1: u2, r2: u3}
bounds:
  r1: [-2, 2]
  r2: [-2, 2]
