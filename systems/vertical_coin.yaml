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
  gains: {ks: 10, bs: 20.1773224, kp: 5.443052637, kd: 0.7573775169, w: 2}   # bs, kp, kd tuned: pcdgen tune systems/vertical_coin.yaml --controller pbsc --evaluations 60 --runs 10 --range ks=10:200 --workers 2 --budget 1500 --fragment out/tune/vertical_coin-pbsc.yaml --report out/tune/vertical_coin-pbsc.md --log out/tune/vertical_coin-pbsc.json
  pbvc:
    # PBVC's own ks, w, bs, kp, kd: tuned: pcdgen tune systems/vertical_coin.yaml --controller pbvc --free ks w bs kp kd --range ks=5:200 --evaluations 40 --runs 10 --workers 2 --budget 1500 --time-budget 1700 --fragment out/tune/vertical_coin-pbvc.yaml --report out/tune/vertical_coin-pbvc.md --log out/tune/vertical_coin-pbvc.json
    gains: {ks: 24.40757909, w: 2.988229826, bs: [16.29157856], kp: [5.515591596], kd: [0.7596947851]}
    target: {theta: pi/4}
    profile: {theta: w*t}
    stop: {kappa: 1e-3, phi: 0.048815158178437235}   # ε/ks = 0.002: the paper's certified set (ks = 50, ϕs ≤ 0.1), |s − s_d| ≤ 0.063; scaled with ks by the tune above
  pbsc:
    # PBSC's own ks, bs, kp, kd (the PBVC keeps control.gains' bs, kp, kd): ks tuned with the paper's set
    # (pcdgen tune systems/vertical_coin.yaml --controller pbsc --evaluations 60 --runs 10 --range ks=10:200 --workers 2 --budget 1500);
    # then, with the designed set below and traction.command_margin: pcdgen tune systems/vertical_coin.yaml --controller pbsc --evaluations 40 --runs 10 --range ks=10:200 --workers 2 --budget 1500 --time-budget 1700 --fragment out/tune/vertical_coin-pbsc.yaml --report out/tune/vertical_coin-pbsc.md --log out/tune/vertical_coin-pbsc.json
    gains: {ks: 41.1464069, bs: [19.73881644], kp: [6.931212442], kd: [0.7573775169]}
    # The D-optimal set of `pcdgen design systems/vertical_coin.yaml --no-separation --write-spec F`
    # (Theorem 4; margin 2540 against the paper's {0, π/2, π}'s 992, D 0.0387 against 0.0270):
    # with the paper's set this PBSC stops at 12.3 s, with this one at 4.8 s (docs/results.md).
    switching: [{theta: -1.121689944}, {theta: 0.9727051589}, {theta: 3.067100261}]
    # δm and εv: from Theorem 3 and Lemma 2 at generation (D of the manifolds, σ(bs), Hs)
    eps_r: 0.1        # practice: theta within 0.1 rad of theta_sigma before a switch
    delta_m: 0.009189701116   # tuned: pcdgen tune systems/vertical_coin.yaml --controller pbsc --evaluations 50 --runs 10 --workers 2 --budget 1500 --fragment out/tune/vertical_coin-pbsc.yaml --report out/tune/vertical_coin-pbsc.md --log out/tune/vertical_coin-pbsc.json
    stop: {kappa: 1e-3, phi: 0.0822928138}   # ε/ks = 0.002: the paper's certified set (ks = 50, ϕs ≤ 0.1), |s − s_d| ≤ 0.063; tuned: pcdgen tune systems/vertical_coin.yaml --controller pbsc --evaluations 60 --runs 10 --range ks=10:200 --workers 2 --budget 1500 --fragment out/tune/vertical_coin-pbsc.yaml --report out/tune/vertical_coin-pbsc.md --log out/tune/vertical_coin-pbsc.json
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
# command_margin: the controller keeps every command within 0.95 μN at the contact (the
# traction-limited command, docs/deploy.md): with the designed switching set the PBSC's first
# transient asks up to 1.08 μN on 0.18 % of the samples otherwise.
traction:
  mu: 0.8
  command_margin: 0.95
  contacts:
    rim: {normal: m*9.81, force: [lambda1, lambda2]}
