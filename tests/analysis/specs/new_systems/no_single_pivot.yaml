# Constraint u dx + (u-1) dy + (u+1) dz = 0: each coefficient vanishes somewhere in the bounds
# (u = 0, 1, -1), and each of the three eliminations divides by one of them, so every pivot basis
# loses rank inside the bounds although As never vanishes (its coefficients have no common zero).
# The basis (0, u+1, 1-u), (-2, -u, u) has maximal minors 2u+2, 2-2u, 2u, whose squares add up to
# 12u^2 + 8 > 0: it is valid for every u.
system: no_single_pivot
description: A row on which every single-pivot null-space basis degenerates inside the bounds, while a combined basis is valid everywhere.
parameters:
  m: {value: 1.0, unit: kg, description: mass}
  J: {value: 0.25, unit: kg m^2, description: shape inertia}
coordinates:
  s: [x, y, z]
  r: [u]
kinetic_energy: m/2*(dx^2 + dy^2 + dz^2) + J/2*du^2
constraints:
  - u*dx + (u-1)*dy + (u+1)*dz
actuation:
  inputs: [u1, u2, u3]
  tau: {x: u1, y: u2, u: u3}
bounds:
  u: [-2, 2]
