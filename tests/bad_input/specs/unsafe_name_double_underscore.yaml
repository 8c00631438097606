# Bad input: a coordinate name with '__' (reserved for generated code)
system: coin
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
coordinates:
  s: [x, y, phi]
  r: [theta__r]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta__r^2
constraints:
  - dx - rho*cos(theta__r)*dphi
  - dy - rho*sin(theta__r)*dphi
