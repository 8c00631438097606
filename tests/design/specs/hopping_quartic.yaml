# The hopping robot of systems/hopping_robot.yaml with a non-quadratic navigation potential
# (a quartic term in the body angle): the switching manifolds G_σ are curves, not lines, and
# the separation distance D must be found by Ipopt (tests/design/design_test.cpp).
system: hopping_quartic
parameters:
  Ib: {value: 0.5}
  ml: {value: 1.0}
coordinates:
  s: [theta_b, theta_l]
  r: [l]
kinetic_energy: Ib/2*dtheta_b^2 + ml*l^2/2*dtheta_l^2 + ml/2*dl^2
constraints:
  - Ib*dtheta_b + ml*l^2*dtheta_l
actuation:
  inputs: [tau_w, f_l]
  tau: {theta_b: tau_w, theta_l: -tau_w, l: f_l}
bounds:
  l: [0.5, 1.5]
control:
  target: {theta_b: 0, theta_l: 0, l: 1}
  potential: 7/2*theta_b^2 + 47/2*theta_l^2 + 25*theta_b^4
  gains: {bs: 2, kp: 100, kd: 20, lc: 1, a: 0.25, w: 4}
  pbvc:
    profile: {l: lc + a*sin(w*t)}
    stop: {phi: 0.03}
  pbsc:
    switching: [{l: 0.6}, {l: 1.4}]
    delta_m: 0.001
    eps_v: 0.01
    stop: {phi: 0.03}
simulation: {q0: {theta_b: 0.6, theta_l: -0.4, l: 1}, t_final: 10}
design:
  window: 2
  vary: {lc: [0.5, 1.5], a: [0, 0.5], w: [1, 6]}
