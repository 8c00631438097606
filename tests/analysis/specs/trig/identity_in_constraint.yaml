# A screw whose lead is written with sin^2 + cos^2 = 1 in it: dx = a*(cos(theta)^2 + sin(theta)^2)*dtheta
# with theta a constrained coordinate. The coefficient is the constant a, so the constraint depends
# only on r (eq. 3), as does M given with the same identity: the system is screw_plain.yaml.
system: screw_identity
description: Screw with the lead written through sin^2 + cos^2 = 1 (identity in As and M).
parameters:
  m:  {value: 2.0, unit: kg, description: nut mass}
  J:  {value: 0.5, unit: kg m^2, description: screw inertia}
  Ih: {value: 0.1, unit: kg m^2, description: arm inertia}
  a:  {value: 0.3, unit: m, description: lead over 2 pi}
coordinates:
  s: [x, theta]
  r: [phi]
inertia_matrix:
  - [m, 0, 0]
  - [0, J*(cos(theta)^2 + sin(theta)^2), 0]
  - [0, 0, Ih]
constraints:
  - dx - a*(cos(theta)^2 + sin(theta)^2)*dtheta
actuation:
  inputs: [u_screw, u_arm]
  tau: {theta: u_screw, phi: u_arm}
bounds:
  phi: [-pi, pi]
