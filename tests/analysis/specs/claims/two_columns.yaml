# Two admissible directions of s (k = 2 columns in Ds) whose constraint depends on the shape l:
# Gram-Schmidt under --normalize gives entries with square roots of functions of l, and Hs, Qs
# carry their time derivatives. β = 0 (no coupling of s and r in M), so every claim is true.
system: two_columns
parameters:
  m: {value: 1.5, unit: kg, description: point mass}
  J: {value: 0.2, unit: kg m^2, description: shape inertia}
coordinates:
  s: [x, y, z]
  r: [l]
kinetic_energy: m/2*(dx^2 + dy^2 + dz^2) + m*l^2/2*dz^2 + J/2*dl^2
constraints:
  - dx + l*dy + dz
bounds:
  l: [0.5, 2]
