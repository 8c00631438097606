# Bad input: 1/(sin^2 + cos^2 - 1) is 1/0 once simplified (was power::eval(): division by zero, exit 3)
system: coin
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
coordinates:
  s: [x, y, phi]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2 + dtheta^2/(sin(theta)^2 + cos(theta)^2 - 1)
constraints:
  - dx - rho*cos(theta)*dphi
  - dy - rho*sin(theta)*dphi
