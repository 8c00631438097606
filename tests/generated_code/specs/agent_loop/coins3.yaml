# Three vertical coins (Sec. V-B's coin, stacked as in Sec. V-C) in a path formation: a multi-agent
# system that is not in the paper, for agent_loop_equivalence_test (its agents' masses differ).
system: coins3
parameters:
  m:   {value: 2.0, unit: kg}
  J:   {value: 1.5}
  Ih:  {value: 0.2}
  rho: {value: 1.0}
agents:
  count: 3
  parameters:
    m: [2.0, 1.5, 3.0]
    J: [1.5, 1.0, 2.0]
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
  target: {theta: 0}
  gains: {ks: 5, bs: 5, kp: 5, kd: 2.4, w: 2}
  potential: {formation: {graph: path, gain: ks, position: [x, y], offsets: [[0, 0], [1, 0], [2, 1]]}}
  pbvc: {profile: {theta: w*t}, stop: {kappa: 1e-3, phi: 0.02}}
  pbsc: {switching: [{theta: 0}, {theta: pi/2}], separation: 0.1, stop: {kappa: 1e-3, phi: 0.02}}
