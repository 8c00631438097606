# Bad input: coordinates.angles names phi, a constrained coordinate (only r is compared modulo 2π)
system: coin
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
coordinates:
  s: [x, y, phi]
  r: [theta]
  angles: [theta, phi]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2
constraints:
  - dx - rho*cos(theta)*dphi
  - dy - rho*sin(theta)*dphi
actuation:
  inputs: [u1, u2]
  tau: {phi: u1, theta: u2}
