# Hostile names (issue 11): the vertical coin with the system named std, gains named like macros
# (of the C library, POSIX, Eigen, and linux/unix under gnu++20), parameters named like the
# generated types and the runtime's namespace, coordinates named like the generated functions'
# arguments (P, G, M) and inputs named like macros. See hostile_names_test.sh.
system: std
parameters:
  Model: 1.0
  Params: 1.0
  Gains: 0.75
  Kinematics: 0.75
  DynamicTerms: 0.1
  Mat: 0.1
  Vec: 0.5
  pcdgen: 2.0
  std: 1.0
  PCDGEN_RUNTIME_VERSION: 1.0
coordinates:
  s: [P, G, M]
  r: [sigma]
kinetic_energy: (Model + Params)/2*(dP^2 + dG^2) + (Gains + Kinematics)/2*dM^2 + (DynamicTerms + Mat)/2*dsigma^2
constraints:
  - dP - Vec*pcdgen*std*cos(sigma)*dM
  - dG - Vec*pcdgen*PCDGEN_RUNTIME_VERSION*sin(sigma)*dM
actuation:
  inputs: [stdin, stderr]
  tau: {M: stdin, sigma: stderr}
bounds:
  sigma: [-pi, pi]
control:
  target: {P: 0, G: 0, M: 0, sigma: pi/3}
  potential: >-
    (NAN + INFINITY + HUGE_VAL + CHAR_BIT + SIZE_MAX + EXIT_FAILURE + M_PI + EOF + errno
    + EIGEN_DEFAULT_DENSE_INDEX_TYPE)/2*(P^2 + G^2 + M^2)
  gains:
    NAN: 1
    INFINITY: 1
    HUGE_VAL: 1
    CHAR_BIT: 1
    SIZE_MAX: 1
    EXIT_FAILURE: 1
    M_PI: 1
    EOF: 1
    errno: 1
    EIGEN_DEFAULT_DENSE_INDEX_TYPE: 1
    linux: 1
    unix: 1
    bs: 10
    kp: 5
    kd: 2.4
  pbvc:
    target: {sigma: pi/4}
    profile: {sigma: (linux + unix)*t}
    stop: {kappa: 1e-3, phi: 0.1}
    gains: {linux: 0.5}
  pbsc:
    switching: [{sigma: 0}, {sigma: pi/2}, {sigma: pi}]
    eps_r: 0.1
    stop: {kappa: 1e-3, phi: 0.1}
simulation: {q0: {P: 1, G: -1, M: 0.5, sigma: 0}, dq0: zero, t_final: 40, dt: 1e-3}
