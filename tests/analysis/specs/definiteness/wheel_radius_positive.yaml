# The wheel of wheel_radius_through_zero.yaml with l in [0.05, 0.6]: Hs = 3/2 m l^2 >= 3/2 m (0.05)^2
# and the pivots of M = diag(m, m l^2/2, mr) are positive on the bounds, so both claims are proved.
system: wheel_radius_positive
description: Rolling wheel whose radius is a shape coordinate kept away from zero.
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
  l: [0.05, 0.6]
control:
  target: {x: 0, phi: 0, l: 0.3}
  potential: ks/2*x^2
  gains: {ks: 4, bs: 2, kp: 10, kd: 6}
