# Bad input: one entry of an inertia_matrix depends on the constrained coordinate x; the error is at
# that entry (row 2, column 2), not at the matrix's first row
system: coin
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
coordinates:
  s: [x, y, phi]
  r: [theta]
inertia_matrix:
  - [m, 0, 0, 0]
  - [0, m*(1 + x^2), 0, 0]
  - [0, 0, J, 0]
  - [0, 0, 0, Ih]
constraints:
  - dx - rho*cos(theta)*dphi
  - dy - rho*sin(theta)*dphi
