# Bad input: the coefficient rho*(cos(phi + theta) - cos(phi)*cos(theta)) is -rho*sin(phi)*sin(theta)
# modulo the angle-addition identities: it still depends on the constrained coordinate phi
system: coin
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
coordinates:
  s: [x, y, phi]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2
constraints:
  - dx - rho*cos(theta)*dphi
  - dy - rho*(cos(phi + theta) - cos(phi)*cos(theta))*dphi
