# Bad input: control.pbsc.gains.bs is negative
system: coin_rotor
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0, Jr: 0.05}
coordinates:
  s: [x, y, phi]
  r: [theta, psi]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2 + Jr/2*dpsi^2
constraints:
  - dx - rho*cos(theta)*dphi
  - dy - rho*sin(theta)*dphi
actuation:
  inputs: [u1, u2, u3]
  tau: {phi: u1, theta: u2, psi: u3}
control:
  target: {x: 0, y: 0, phi: 0, theta: 1, psi: 0}
  gains: {ks: 10, bs: 10, kp: 5, kd: 2.4}
  pbsc:
    gains: {bs: -1}
