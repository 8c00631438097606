# Bad input: control.free names theta, on which the constraint (and so Ds and the manifolds) depends
system: coin
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
coordinates:
  s: [x, y, phi]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2
constraints:
  - dx - rho*cos(theta)*dphi
  - dy - rho*sin(theta)*dphi
actuation:
  inputs: [u1, u2]
  tau: {phi: u1, theta: u2}
control:
  target: {x: 0, y: 0, phi: 0}
  free: [theta]
  gains: {ks: 10, bs: 10, kp: 5, kd: 2.4}
