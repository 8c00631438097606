# Constraint u dx + dy + dz = 0. Pivoting on the first coefficient u gives the fraction-free
# columns (1, -u, 0), (1, 0, -u), which coincide at u = 0 although As keeps full rank there;
# pivoting on the constant coefficient of dy gives (1, -u, 0), (0, -1, 1), valid everywhere.
system: naive_pivot
description: A row whose first coefficient vanishes at u = 0; a naive pivot degenerates, another basis is valid everywhere.
parameters:
  m: {value: 1.0, unit: kg, description: mass}
  J: {value: 0.25, unit: kg m^2, description: shape inertia}
coordinates:
  s: [x, y, z]
  r: [u]
kinetic_energy: m/2*(dx^2 + dy^2 + dz^2) + J/2*du^2
constraints:
  - u*dx + dy + dz
actuation:
  inputs: [u1, u2, u3]
  tau: {x: u1, y: u2, u: u3}
bounds:
  u: [-2, 2]
