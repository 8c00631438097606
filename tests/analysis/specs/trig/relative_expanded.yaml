# relative_angles.yaml multiplied out by hand.
system: relative_expanded
description: Disc steered by the relative angle of two links (multiplied out).
parameters:
  m:   {value: 2.0, unit: kg, description: mass}
  J:   {value: 0.4, unit: kg m^2, description: rolling inertia}
  I1:  {value: 0.2, unit: kg m^2, description: first link inertia}
  I2:  {value: 0.3, unit: kg m^2, description: second link inertia}
  rho: {value: 0.5, unit: m, description: disc radius}
coordinates:
  s: [x, y, phi]
  r: [theta1, theta2]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + I1/2*dtheta1^2 + I2/2*dtheta2^2 + I2*(cos(theta1)*cos(theta2) + sin(theta1)*sin(theta2))*dtheta1*dtheta2/4
constraints:
  - dx - rho*(cos(theta1)*cos(theta2) + sin(theta1)*sin(theta2))*dphi
  - dy - 2*rho*(sin(theta1)*cos(theta2) - cos(theta1)*sin(theta2))*(cos(theta1)*cos(theta2) + sin(theta1)*sin(theta2))*dphi
actuation:
  inputs: [u_roll, u1, u2]
  tau: {phi: u_roll, theta1: u1, theta2: u2}
bounds:
  theta1: [-pi, pi]
  theta2: [-pi, pi]
