# A wheel rolling on a line whose radius l is a shape coordinate (a telescoping rim), l in
# [-0.6, 0.6]: rolling dx = l dphi gives Ds = [l; 1] and Hs = m l^2 + m l^2/2 = 3/2 m l^2, which
# vanishes at l = 0, inside the bounds; so does M's entry m l^2/2 of the spin. Both claims are
# refuted at l = 0 (exact), Theorems 2 and 3 do not apply and `generate` refuses.
system: wheel_radius_through_zero
description: Rolling wheel whose radius is a shape coordinate ranging through zero.
parameters:
  m:  {value: 2.0, unit: kg, description: mass of the rim}
  mr: {value: 0.5, unit: kg, description: mass moved by the radius actuator}
coordinates:
  s: [x, phi]
  r: [l]
kinetic_energy: m/2*dx^2 + m*l^2/4*dphi^2 + mr/2*dl^2
constraints:
  - dx - l*dphi
actuation:
  inputs: [u_spin, u_radius]
  tau: {phi: u_spin, l: u_radius}
bounds:
  l: [-0.6, 0.6]
control:
  target: {x: 0, phi: 0, l: 0.3}
  potential: ks/2*x^2
  gains: {ks: 4, bs: 2, kp: 10, kd: 6}
