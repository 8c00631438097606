# Hostile names (issue 11): the vertical coin of systems/vertical_coin.yaml with the system named
# like the runtime's namespace, parameters named like macros (of the C library, POSIX, Eigen, and
# linux/unix under gnu++20), gains named like the generated Gains fields, and coordinates named
# like the generated functions' arguments and temporaries. tests/generated_code/hostile_names_test.sh
# generates it and compiles the header with -Werror in both dialects.
system: pcdgen
parameters:
  NAN: 0.5
  INFINITY: 0.5
  HUGE_VAL: 0.5
  CHAR_BIT: 0.5
  SIZE_MAX: 0.75
  EXIT_FAILURE: 0.75
  M_PI: 0.1
  EOF: 0.1
  errno: 0.5
  EIGEN_DEFAULT_DENSE_INDEX_TYPE: 0.25
  linux: 0.125
  unix: 0.125
coordinates:
  s: [q, t0, rhs0]
  r: [r]
kinetic_energy: >-
  (NAN + INFINITY + HUGE_VAL + CHAR_BIT)/2*(dq^2 + dt0^2) + (SIZE_MAX + EXIT_FAILURE)/2*drhs0^2
  + (M_PI + EOF)/2*dr^2
constraints:
  - dq - (errno + EIGEN_DEFAULT_DENSE_INDEX_TYPE + linux + unix)*cos(r)*drhs0
  - dt0 - (errno + EIGEN_DEFAULT_DENSE_INDEX_TYPE + linux + unix)*sin(r)*drhs0
actuation:
  inputs: [u, tau0]
  tau: {rhs0: u, r: tau0}
bounds:
  r: [-pi, pi]
control:
  target: {q: 0, t0: 0, rhs0: 0, r: pbsc_eps_dr*pi/3}
  potential: >-
    (pbsc_delta_m + pbsc_eps_v + pbsc_eps_v_bound + pbsc_separation + pbsc_manifold_separation
    + pbsc_settle + pbvc_stop_kappa + pbvc_stop_phi + pbsc_stop_kappa + pbsc_stop_phi)/2*(q^2 + t0^2 + rhs0^2)
  gains:
    pbsc_delta_m: 1
    pbsc_eps_v: 1
    pbsc_eps_v_bound: 1
    pbsc_separation: 1
    pbsc_manifold_separation: 1
    pbsc_settle: 1
    pbvc_stop_kappa: 1
    pbvc_stop_phi: 1
    pbsc_stop_kappa: 1
    pbsc_stop_phi: 1
    pbsc_eps_r: 2
    pbsc_eps_dr: 1
    bs: 10
    kp: 5
    kd: 2.4
  pbvc:
    target: {r: pi/4}
    profile: {r: pbsc_eps_r*t}
    stop: {kappa: 1e-3, phi: 0.1}
    gains: {pbsc_eps_r: 1.5}
  pbsc:
    switching: [{r: 0}, {r: pi/2}, {r: pi}]
    eps_r: 0.1
    stop: {kappa: 1e-3, phi: 0.1}
    gains: {pbsc_delta_m: 1.5}
simulation: {q0: {q: 1, t0: -1, rhs0: 0.5, r: 0}, dq0: zero, t_final: 40, dt: 1e-3}
