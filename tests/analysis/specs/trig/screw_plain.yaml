# identity_in_constraint.yaml with the identity simplified by hand.
system: screw_plain
description: Screw with the lead a (the identity of screw_identity simplified).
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
  - [0, J, 0]
  - [0, 0, Ih]
constraints:
  - dx - a*dtheta
actuation:
  inputs: [u_screw, u_arm]
  tau: {theta: u_screw, phi: u_arm}
bounds:
  phi: [-pi, pi]
