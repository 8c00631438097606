# A roller whose contact engages through the factor (r1 - r2): the row
# (r1 - r2)*(r1*dx + (r2 - 1)*dy) = 0 loses rank on the whole diagonal r1 = r2 (a curve) and at
# the isolated point (r1, r2) = (0, 1) off the diagonal.
system: curve_and_point_drop
description: Constraint row vanishing on the curve r1 = r2 and at the isolated point (0, 1).
parameters:
  m: {value: 1.0, unit: kg, description: mass}
  J: {value: 0.1, unit: kg m^2, description: shape inertia}
coordinates:
  s: [x, y]
  r: [r1, r2]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*(dr1^2 + dr2^2)
constraints:
  - (r1 - r2)*(r1*dx + (r2 - 1)*dy)
actuation:
  inputs: [u1, u2, u3]
  tau: {x: u1, r1: u2, r2: u3}
bounds:
  r1: [-2, 2]
  r2: [-2, 2]
