# A planar body with its centre of mass a distance d ahead of the reference point (x, y), with no
# wheel contact at all: p = 0, Ds = I, and the inertia coupling between (x, y) and theta gives a
# nonzero beta.
system: free_body_offset_com
description: Unconstrained planar body with an offset centre of mass (p = 0, beta != 0).
parameters:
  m:  {value: 1.0, unit: kg, description: mass}
  Ic: {value: 0.1, unit: kg m^2, description: inertia about the centre of mass}
  d:  {value: 0.2, unit: m, description: offset of the centre of mass}
coordinates:
  s: [x, y]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + m*d*dtheta*(cos(theta)*dy - sin(theta)*dx) + (Ic + m*d^2)/2*dtheta^2
constraints: []
actuation:
  inputs: [fx, fy, tq]
  tau: {x: fx, y: fy, theta: tq}
