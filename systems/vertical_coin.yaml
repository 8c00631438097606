# Vertical coin (rolling disk), paper Sec. V-B, Fig. 6-7.
system: vertical_coin
description: Vertical coin rolling without slipping on a plane (Lee & Lui 2017, Sec. V-B).
parameters:   # uncertain: the true value lies within ±60 % (Sec. IV-D controllers, docs/robustness.md)
  m:   {value: 2.0, unit: kg, description: mass, uncertain: 0.6}
  J:   {value: 1.5, unit: kg m^2, description: rolling moment of inertia, uncertain: 0.6}
  Ih:  {value: 0.2, unit: kg m^2, description: heading moment of inertia (the paper's I), uncertain: 0.6}
  rho: {value: 1.0, unit: m, description: rolling radius (the paper's r)}
coordinates:
  s: [x, y, phi]
  r: [theta]
units: {x: m, y: m, phi: rad, u_roll: N m, u_steer: N m}     # theta is an angle: rad
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2
constraints:
  - dx - rho*cos(theta)*dphi
  - dy - rho*sin(theta)*dphi
actuation:
  inputs: [u_roll, u_steer]
  tau: {phi: u_roll, theta: u_steer}
  # Limits assumed for a 2 kg coin of 1 m radius (docs/results.md): 20 N m rolling and steering.
  actuators:
    u_roll: {torque_limit: 20}
    u_steer: {torque_limit: 20}
bounds:
  theta: [-pi, pi]
control:
  target: {x: 0, y: 0, phi: 0, theta: pi/3}
  potential: ks/2*(x^2 + y^2 + phi^2)
  gains: {ks: 10, bs: 10, kp: 5, kd: 2.4, w: 2}   # tuned within the 20 N m limits (docs/results.md); the paper has ks = 50
  pbvc:
    target: {theta: pi/4}
    profile: {theta: w*t}
    stop: {kappa: 1e-3, phi: 0.1}
  pbsc:
    switching: [{theta: 0}, {theta: pi/2}, {theta: pi}]
    # δm and εv: from Theorem 3 and Lemma 2 at generation (D of the manifolds, σ(bs), Hs)
    eps_r: 0.1        # practice: theta within 0.1 rad of theta_sigma before a switch
    stop: {kappa: 1e-3, phi: 0.1}
simulation: {q0: {x: 1, y: -1, phi: 0.5, theta: 0}, dq0: zero, t_final: 40, dt: 1e-3}   # PBSC under Th. 3 needs ~22 s
# `pcdgen simulate --plant mujoco`: MuJoCo's contacts instead of the exact constraint (docs/physics.md).
plant:
  mjcf: mjcf/vertical_coin.xml
  joints: {x: coin_x, y: coin_y, phi: coin_roll, theta: coin_yaw}
  actuators: {u_roll: roll_motor, u_steer: steer_motor}
  friction: 0.8
  slip_geoms: [rim]

# Traction (runtime/pcdgen/traction.hpp): the coin's whole weight rests on its one contact point,
# N = m g (g = 9.81 m/s²), μ = 0.8 (rubber rim on a hard floor). The rows of the rolling
# constraint act on x and y with unit coefficients, so (λ1, λ2) is the horizontal force the ground
# has to supply at the contact; the steering torque u_steer is assumed to come from the axle of a
# vertical-coin mechanism, not from friction.
traction:
  mu: 0.8
  contacts:
    rim: {normal: m*9.81, force: [lambda1, lambda2]}
