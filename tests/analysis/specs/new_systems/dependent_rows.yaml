# Three Pfaffian rows of which the third is u*(row 1) - (row 2): pcdgen must reject the spec
# with a located "constraint rows are dependent" error on the third row.
system: dependent_rows
description: A chained-form constraint with a redundant third row (expected input error).
parameters:
  m: {value: 1.0, unit: kg, description: mass}
  J: {value: 0.2, unit: kg m^2, description: shape inertia}
coordinates:
  s: [x, y, z]
  r: [u]
kinetic_energy: m/2*(dx^2 + dy^2 + dz^2) + J/2*du^2
constraints:
  - dx - u*dz
  - dy - u^2*dz
  - u*dx - dy
bounds:
  u: [-2, 2]
