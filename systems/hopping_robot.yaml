# Hopping robot in flight (paper Sec. V-A, Fig. 4-5): body angle θb, leg angle θl, leg length l.
# The "constraint" is zero angular momentum about the hip, Ib dθb + ml l² dθl = 0.
system: hopping_robot
description: Hopping robot in its flight phase, rotational motion only (Lee & Lui 2017, Sec. V-A).
parameters:   # uncertain: the true value lies within ±60 % (Sec. IV-D controllers, docs/robustness.md)
  Ib:    {value: 0.5, unit: kg m^2, description: body moment of inertia, uncertain: 0.6}
  ml:    {value: 1.0, unit: kg, description: "leg mass, concentrated at distance l", uncertain: 0.6}
  d:     {value: 0.5, unit: m, description: shortest leg length used by the controllers}
  alpha: {value: 2.0, unit: "1", description: "leg extension ratio: l lies in [d, (1+alpha) d]"}
coordinates:
  s: [theta_b, theta_l]
  r: [l]
units: {theta_b: rad, theta_l: rad, l: m, tau_w: N m, f_l: N}   # for the CSV's column schema
kinetic_energy: Ib/2*dtheta_b^2 + ml*l^2/2*dtheta_l^2 + ml/2*dl^2
constraints:
  - Ib*dtheta_b + ml*l^2*dtheta_l
actuation:
  inputs: [tau_w, f_l]          # hip torque acting on θb − θl, leg force
  tau: {theta_b: tau_w, theta_l: -tau_w, l: f_l}
  # Limits assumed for a robot of this size (docs/results.md): 20 N m at the hip, 50 N on the leg.
  actuators:
    tau_w: {torque_limit: 20}
    f_l: {torque_limit: 50}
bounds:
  l: [d, (1 + alpha)*d]
control:
  target: {theta_b: pi/4, theta_l: 3*pi/4, l: 1}
  potential: 47/2*(0.15*(theta_b - pi/4)^2 + (theta_l - 3*pi/4)^2)   # K = 47 diag(0.15, 1)
  gains: {bs: 4.786209095, kp: 84.92255757, kd: 8.598665115, w: 4}   # bs, kp, kd tuned: pcdgen tune systems/hopping_robot.yaml --controller pbsc --evaluations 30 --runs 8 --workers 2 --budget 1500 --fragment out/tune/hopping_robot-pbsc.yaml --report out/tune/hopping_robot-pbsc.md --log out/tune/hopping_robot-pbsc.json
  pbvc:
    # PBVC's own bs, kp, kd and w (the PBSC keeps control.gains'): tuned: pcdgen tune systems/hopping_robot.yaml --controller pbvc --free bs kp kd w --evaluations 20 --runs 8 --workers 2 --budget 1500 --time-budget 1700 --fragment out/tune/hopping_robot-pbvc.yaml --report out/tune/hopping_robot-pbvc.md --log out/tune/hopping_robot-pbvc.json
    gains: {bs: [1.672941518], kp: [64.38167639], kd: [3.570541058], w: 4.774963732}
    profile: {l: d*(1 + alpha/2) + d*alpha/2*sin(w*t)}
    stop: {kappa: 1e-3, phi: 0.03}
  pbsc:
    # PBSC's own bs, kp, kd: tuned: pcdgen tune systems/hopping_robot.yaml --controller pbsc --evaluations 60 --runs 8 --range kp=0.1:3.5 --workers 2 --budget 1500 --time-budget 1700 --fragment out/tune/hopping_robot-pbsc.yaml --report out/tune/hopping_robot-pbsc.md --log out/tune/hopping_robot-pbsc.json
    gains: {bs: [8.479578031], kp: [100.8611951], kd: [7.211453901]}
    switching: [{l: d}, {l: (1 + alpha)*d}]
    # δm and εv: from Theorem 3 and Lemma 2 at generation (D of the manifolds, σ(bs), Hs)
    eps_r: 0.05
    delta_m: 0.00709306133   # tuned: pcdgen tune systems/hopping_robot.yaml --controller pbsc --evaluations 30 --runs 8 --workers 2 --budget 1500 --fragment out/tune/hopping_robot-pbsc.yaml --report out/tune/hopping_robot-pbsc.md --log out/tune/hopping_robot-pbsc.json
    stop: {kappa: 1e-3, phi: 0.03}
simulation: {q0: {theta_b: 0, theta_l: 0, l: 1}, dq0: zero, t_final: 70, dt: 1e-3}   # PBSC under Th. 3 needs ~50 s
# `pcdgen simulate --plant mujoco`: the constraint is MuJoCo's conservation of angular momentum (docs/physics.md).
plant:
  mjcf: mjcf/hopping_robot.xml
  joints: {theta_b: body_angle, theta_l: leg_angle, l: leg_length}
  actuators: {tau_w: hip_motor, f_l: leg_motor}
