# Bad input: theta declared an angle, but a torsion spring V = k/2*theta^2 makes the dynamics
# differ at theta and theta + 2π, so comparing it modulo 2π would be wrong
system: coin
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0, k: 0.5}
coordinates:
  s: [x, y, phi]
  r: [theta]
  angles: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2
potential_energy: k/2*theta^2
constraints:
  - dx - rho*cos(theta)*dphi
  - dy - rho*sin(theta)*dphi
actuation:
  inputs: [u1, u2]
  tau: {phi: u1, theta: u2}
