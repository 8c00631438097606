# Bad input: a command margin above 1 (more than μN)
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
traction:
  mu: 0.8
  command_margin: 1.5
  contacts:
    rim: {normal: m*9.81, force: [lambda1, lambda2]}
