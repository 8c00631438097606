# Bad input: no simulation block, so the start is q = 0, which lies in a disc obstacle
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
  inputs: [u_roll, u_steer]
  tau: {phi: u_roll, theta: u_steer}
control:
  target: {x: 1, y: 1, phi: 0, theta: 0}
  obstacles:
    position: [x, y]
    workspace: [[-2, 2], [-2, 2]]
    discs:
      - {center: [0.1, 0], radius: 0.3}
