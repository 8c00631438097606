# A point in space whose velocity must stay orthogonal to the shape vector r = (r1, r2, r3):
# r1 dx + r2 dy + r3 dz = 0. Away from r = 0 the admissible plane is r-perp, the tangent bundle of
# the sphere: by the hairy-ball theorem no pair of continuous columns spans it on a sphere around
# r = 0, so no single Ds basis is valid everywhere (r = 0, where As vanishes, excluded).
system: normal_plane_sphere
description: Velocity orthogonal to a 3-D shape vector; null-space bundle is TS^2 (no global Ds basis).
parameters:
  m: {value: 1.0, unit: kg, description: mass}
  J: {value: 0.2, unit: kg m^2, description: inertia of each shape axis}
coordinates:
  s: [x, y, z]
  r: [r1, r2, r3]
kinetic_energy: m/2*(dx^2 + dy^2 + dz^2) + J/2*(dr1^2 + dr2^2 + dr3^2)
constraints:
  - r1*dx + r2*dy + r3*dz
actuation:
  inputs: [u1, u2, u3, u4]
  tau: {x: u1, r1: u2, r2: u3, r3: u4}
bounds:
  r1: [-1, 1]
  r2: [-1, 1]
  r3: [-1, 1]
