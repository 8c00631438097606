# A base on a rail along x (the constraint dy = 0) with an arm of point mass ma at la and a
# counterweight mc at lc on the other side, both turning with psi. The coupling of x and psi in the
# kinetic energy is (mc*lc - ma*la)*sin(psi), so M2ᵀDs = (mc*lc - ma*la)*sin(psi): zero for these
# values (3*0.2 = 2*0.3 as the decimals the spec wrote; 0.6000000000000001 against 0.6 in doubles),
# nonzero for almost every other. beta = 0 holds for this robot, not for all parameter values.
system: balanced_arm
description: A rail base with an arm and a counterweight balanced at the spec's values (ma la = mc lc).
parameters:
  mb: {value: 5.0, unit: kg, description: base mass}
  ma: {value: 2.0, unit: kg, description: arm mass}
  la: {value: 0.3, unit: m, description: arm length}
  mc: {value: 3.0, unit: kg, description: counterweight mass}
  lc: {value: 0.2, unit: m, description: counterweight arm}
coordinates:
  s: [x, y]
  r: [psi]
kinetic_energy: >-
  mb/2*(dx^2 + dy^2)
  + ma/2*((dx - la*sin(psi)*dpsi)^2 + (dy + la*cos(psi)*dpsi)^2)
  + mc/2*((dx + lc*sin(psi)*dpsi)^2 + (dy - lc*cos(psi)*dpsi)^2)
constraints:
  - dy
actuation:
  inputs: [u1, u2]
  tau: {x: u1, psi: u2}
