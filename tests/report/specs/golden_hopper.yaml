# The report stage's golden system (tests/report/report_golden_test.cpp): the hopping robot of
# systems/hopping_robot.yaml with the PBVC only. Without a PBSC switching set the report has no
# Ipopt design, so its numbers are those of the analysis alone; Lemma 3's first order still
# degenerates at l = 0, so the report shows a singular set.
system: golden_hopper
description: Hopping robot in flight, the report stage's golden system.
parameters:
  Ib:    {value: 0.5, unit: kg m^2, description: body moment of inertia}
  ml:    {value: 1.0, unit: kg, description: "leg mass, concentrated at distance l"}
  d:     {value: 0.5, unit: m, description: shortest leg length used by the controllers}
  alpha: {value: 2.0, unit: "1", description: "leg extension ratio: l lies in [d, (1+alpha) d]"}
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
  l: [d, (1 + alpha)*d]
control:
  target: {theta_b: pi/4, theta_l: 3*pi/4, l: 1}
  potential: 47/2*(0.15*(theta_b - pi/4)^2 + (theta_l - 3*pi/4)^2)
  gains: {bs: 4, kp: 40, kd: 12.65, w: 4}
  pbvc:
    profile: {l: d*(1 + alpha/2) + d*alpha/2*sin(w*t)}
    stop: {kappa: 1e-3, phi: 0.03}
simulation: {q0: {theta_b: 0, theta_l: 0, l: 1}, dq0: zero, t_final: 70, dt: 1e-3}
