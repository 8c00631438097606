# Vertical coin (rolling disk) of paper Sec. V-B, around two disc obstacles (docs/obstacles.md), with a
# potential whose pull is bounded. The quadratic pull of systems/vertical_coin_obstacles.yaml grows with
# the distance to the goal (ks·‖s‖: 30 at 3 m, against the 20 N m limit); a clipped command has no damping
# left, and from starts far out the coin reached a post faster than 20 N m could brake it within the
# barrier's layer (docs/obstacles.md, "Contacts under saturation"). Here ϕ₀ is the pseudo-Huber form
# ks·c²(sqrt(1 + ‖s‖²/c²) − 1): ks/2·‖s‖² near the goal (the same Hessian ks·I at s_d), a pull of at most
# ks·c = 5 far from it (times the barrier factor near a post, where the barrier pushes back).
system: vertical_coin_obstacles_bounded
description: Vertical coin rolling without slipping on a plane (Lee & Lui 2017, Sec. V-B) around two disc obstacles.
parameters:   # uncertain: the true value lies within ±60 % (Sec. IV-D controllers, docs/robustness.md)
  m:   {value: 2.0, unit: kg, description: mass, uncertain: 0.6}
  J:   {value: 1.5, unit: kg m^2, description: rolling moment of inertia, uncertain: 0.6}
  Ih:  {value: 0.2, unit: kg m^2, description: heading moment of inertia (the paper's I), uncertain: 0.6}
  rho: {value: 1.0, unit: m, description: rolling radius (the paper's r)}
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
  # Limits assumed for a 2 kg coin of 1 m radius (docs/results.md): 20 N m rolling and steering.
  actuators:
    u_roll: {torque_limit: 20}
    u_steer: {torque_limit: 20}
bounds:
  theta: [-pi, pi]
control:
  target: {x: 0, y: 0, phi: 0, theta: pi/3}
  potential: ks*c^2*(sqrt(1 + (x^2 + y^2 + phi^2)/c^2) - 1)   # pseudo-Huber: pull ≤ ks·c
  # Two low posts (at most 4.6 cm high) on the straight line from the start to the goal: the rim
  # of a 1 m coin reaches sqrt(2·ρ·h − h²) = 0.30 m from its contact point at h = 4.6 cm, so the
  # contact point keeps 0.3 m from them (robot_radius). ϕs is the potential above times the
  # barrier factor of docs/obstacles.md.
  obstacles:
    position: [x, y]
    robot_radius: 0.3
    gain: 0.2
    workspace: [[-1.5, 3.5], [-3, 2]]
    discs:
      - {center: [1.35, -0.85], radius: 0.2}
      - {center: [0.55, -0.25], radius: 0.1}
  gains: {c: 0.5, ks: 10, bs: 10, kp: 5, kd: 2.4, w: 2}   # systems/vertical_coin_obstacles.yaml's gains; c: the pull's bound over ks [m]
  pbvc:
    target: {theta: pi/4}
    profile: {theta: w*t}
    stop: {kappa: 1e-3, phi: 0.1}
  pbsc:
    switching: [{theta: 0}, {theta: pi/2}, {theta: pi}]
    # δm and εv: from Theorem 3 and Lemma 2 at generation (D of the manifolds, σ(bs), Hs)
    eps_r: 0.1        # practice: theta within 0.1 rad of theta_sigma before a switch
    stop: {kappa: 1e-3, phi: 0.1}
simulation: {q0: {x: 2.5, y: -1.5, phi: 0.5, theta: 0}, dq0: zero, t_final: 80, dt: 1e-3}
