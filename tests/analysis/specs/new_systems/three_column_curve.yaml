# Four constrained coordinates and one row dx1 + 3/14*(r1 - r2)^2*dx4 = 0 (p = 1, Ds has three
# columns). The first-order span of Lemma 3 loses rank on the curve r1 = r2; the second order
# restores it.
system: three_column_curve
description: One row on four coordinates (three Ds columns), rational coefficient, first-order drop on the curve r1 = r2.
parameters:
  m: {value: 1.0, unit: kg, description: mass per coordinate}
  J: {value: 0.1, unit: kg m^2, description: shape inertia}
coordinates:
  s: [x1, x2, x3, x4]
  r: [r1, r2]
kinetic_energy: m/2*(dx1^2 + dx2^2 + dx3^2 + dx4^2) + (2 + r1^2)*J/2*dr1^2 + J/2*dr2^2
constraints:
  - dx1 + 3/14*(r1 - r2)^2*dx4
actuation:
  inputs: [u1, u2, u3, u4, u5]
  tau: {x2: u1, x3: u2, x4: u3, r1: u4, r2: u5}
bounds:
  r1: [-1, 1]
  r2: [-1, 1]
