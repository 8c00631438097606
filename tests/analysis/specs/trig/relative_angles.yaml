# A rolling disc steered through two links: its heading is theta1 - theta2, and its lateral
# drift follows the doubled relative angle. Written with relative angles; relative_expanded.yaml
# is the same system multiplied out by hand (cos(a - b) = cos a cos b + sin a sin b, sin 2c =
# 2 sin c cos c).
system: relative_angles
description: Disc steered by the relative angle of two links (relative angles written as such).
parameters:
  m:   {value: 2.0, unit: kg, description: mass}
  J:   {value: 0.4, unit: kg m^2, description: rolling inertia}
  I1:  {value: 0.2, unit: kg m^2, description: first link inertia}
  I2:  {value: 0.3, unit: kg m^2, description: second link inertia}
  rho: {value: 0.5, unit: m, description: disc radius}
coordinates:
  s: [x, y, phi]
  r: [theta1, theta2]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + I1/2*dtheta1^2 + I2/2*dtheta2^2 + I2*cos(theta1 - theta2)*dtheta1*dtheta2/4
constraints:
  - dx - rho*cos(theta1 - theta2)*dphi
  - dy - rho*sin(2*theta1 - 2*theta2)*dphi
actuation:
  inputs: [u_roll, u1, u2]
  tau: {phi: u_roll, theta1: u1, theta2: u2}
bounds:
  theta1: [-pi, pi]
  theta2: [-pi, pi]
