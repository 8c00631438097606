# Chained-form-like system with four constrained coordinates driven by one unbounded shape
# coordinate u (no bounds entry; u is not an angle):
#   dx1 = u dx0,  dx2 = u^2/2 dx0,  dx3 = 3/7 u^3 dx0.
# Lemma 3 needs the third derivative of Ds (Chow: brackets [[[X, Y], Y], Y]).
system: chained_four_unbounded
description: Four-state chain driven by an unbounded shape coordinate (Lemma 3 depth 3, rational coefficient 3/7).
parameters:
  m: {value: 1.0, unit: kg, description: mass of each chained coordinate}
  J: {value: 0.5, unit: kg m^2, description: shape inertia}
coordinates:
  s: [x0, x1, x2, x3]
  r: [u]
kinetic_energy: m/2*(dx0^2 + dx1^2 + dx2^2 + dx3^2) + J/2*du^2
constraints:
  - dx1 - u*dx0
  - dx2 - u^2/2*dx0
  - dx3 - 3/7*u^3*dx0
actuation:
  inputs: [u_drive, u_shape]
  tau: {x0: u_drive, u: u_shape}
