# An invented system, not in the paper: the vertical coin of systems/vertical_coin.yaml with a
# torsion spring on its rolling axle, coupled to the heading, and its steering driven through a
# linkage whose ratio varies with the heading. Its stage bodies mix the sines and cosines of the
# angles phi (a shape coordinate) and theta, which they are given, with sines and cosines of other
# arguments (2 theta, theta - phi), which they compute: the test of Model::angles.
system: coin_linkage
description: Vertical coin with an axle spring and a steering linkage (invented for the tests).
parameters:
  m:   {value: 2.0, unit: kg, description: mass}
  J:   {value: 1.5, unit: kg m^2, description: rolling moment of inertia}
  Ih:  {value: 0.2, unit: kg m^2, description: heading moment of inertia}
  rho: {value: 1.0, unit: m, description: rolling radius}
  kg:  {value: 0.5, unit: N m, description: axle spring stiffness}
  a:   {value: 0.2, description: linkage ratio variation}
coordinates:
  s: [x, y, phi]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2
potential_energy: kg*(1 - cos(phi)) + kg/4*sin(theta - phi)^2
constraints:
  - dx - rho*cos(theta)*dphi
  - dy - rho*sin(theta)*dphi
actuation:
  inputs: [u_roll, u_steer]
  tau: {phi: u_roll, theta: (1 + a*cos(2*theta))*u_steer}
  actuators:
    u_roll: {torque_limit: 20}
    u_steer: {torque_limit: 20}
bounds:
  theta: [-pi, pi]
control:
  target: {x: 0, y: 0, phi: 0, theta: pi/3}
  potential: ks/2*(x^2 + y^2 + phi^2)
  gains: {ks: 10, bs: 10, kp: 5, kd: 2.4, w: 2}
  pbvc:
    target: {theta: pi/4}
    profile: {theta: w*t}
    stop: {kappa: 1e-3, phi: 0.1}
  pbsc:
    switching: [{theta: 0}, {theta: pi/2}, {theta: pi}]
    eps_r: 0.1
    stop: {kappa: 1e-3, phi: 0.1}
simulation: {q0: {x: 1, y: -1, phi: 0.5, theta: 0}, dq0: zero, t_final: 40, dt: 1e-3}
