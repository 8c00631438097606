# coin_own_gains.yaml with the gains the other way round: control.gains holds what PBVC has
# there, and PBSC sets its own (tests/generated_code/own_gains_test.cpp).
system: coin_shared_gains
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
bounds:
  theta: [-pi, pi]
control:
  target: {x: 0, y: 0, phi: 0, theta: 1, psi: 0}
  potential: ks/2*(x^2 + y^2 + phi^2)
  gains: {ks: 10, bs: 6, kp: [9, 7], kd: 2.4, w: 2}
  pbvc:
    gains: {}
    profile: {theta: w*t}
    stop: {kappa: 1e-3, phi: 0.1}
  pbsc:
    gains: {bs: 10, kp: 5, kd: [3.5, 3.5]}
    switching: [{theta: 0, psi: 0}, {theta: pi/2, psi: 0}]
    delta_m: 0.5
    eps_v: 0.3
    eps_r: 0.1
    stop: {kappa: 1e-3, phi: 0.1}
simulation: {q0: {x: 1, y: -1, phi: 0.5, theta: 0, psi: 0.3}, dq0: zero, t_final: 6, dt: 1e-3, control_rate: 100}
