# Bad input: a parameter's 'value' field that is not a number
system: coin
parameters:
  m: {value: 2.0, unit: kg}
  J: {value: 1.5, unit: kg m^2}
  Ih: {value: 0.2 kg, unit: kg m^2}
  rho: {value: 1.0, unit: m}
coordinates:
  s: [x, y, phi]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2
constraints:
  - dx - rho*cos(theta)*dphi
  - dy - rho*sin(theta)*dphi
