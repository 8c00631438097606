# Hostile names (issue 11): the vertical coin with the system named Model, coordinates that are
# C++20 keywords missing from the spec reader's reserved words (char8_t, char16_t) or macros under
# gnu++20 (linux, unix), parameters and gains named like the generated functions' arguments and
# locals (v and v0 as state_terms has them, u0 and f as stage_terms has them), inputs named like macros. hostile_names_test.sh also
# generates it under other system names.
system: Model
parameters:
  B: 2.0
  C: 1.5
  k: 0.2
  d: 1.0
  det: 1.0
  bound: 1.0
  v: 1.0
  v0: 1.0
  u0: 1.0
  f: 1.0
coordinates:
  s: [char8_t, char16_t, linux]
  r: [unix]
kinetic_energy: B/2*(dchar8_t^2 + dchar16_t^2) + C/2*dlinux^2 + k*u0*f/2*dunix^2
constraints:
  - dchar8_t - d*det*v*cos(unix)*dlinux
  - dchar16_t - d*bound*v0*sin(unix)*dlinux
actuation:
  inputs: ["NULL", offsetof]
  tau: {linux: "NULL", unix: offsetof}
bounds:
  unix: [-pi, pi]
control:
  target: {char8_t: 0, char16_t: 0, linux: 0, unix: pi/3}
  potential: u/2*(char8_t^2 + char16_t^2 + linux^2)
  gains: {u: 10, q0: 2, dq0: 1, bs: 10, kp: 5, kd: 2.4}
  pbvc:
    target: {unix: dq0*pi/4}
    profile: {unix: q0*t}
    stop: {kappa: 1e-3, phi: 0.1}
  pbsc:
    switching: [{unix: 0}, {unix: pi/2}, {unix: pi}]
    eps_r: 0.1
    stop: {kappa: 1e-3, phi: 0.1}
simulation: {q0: {char8_t: 1, char16_t: -1, linux: 0.5, unix: 0}, dq0: zero, t_final: 40, dt: 1e-3}
