# Bad input: coordinates.s given as a scalar instead of a list
system: coin
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
coordinates:
  s: x
  r: [theta]
kinetic_energy: m/2*dx^2 + Ih/2*dtheta^2
constraints:
  - dx - rho*cos(theta)*dtheta
