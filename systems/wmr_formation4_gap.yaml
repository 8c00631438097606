# The 4-robot formation of Sec. V-C through a gap narrower than the formation (docs/obstacles.md):
# the unit square must cross a wall at x = 0 whose opening is 0.7 m wide (0.5 m for the centres of
# robots of radius 0.1 m), to the same square on the other side. Each robot has its own goal
# position (the obstacles' barriers need one known goal), so ϕ₀ is the quadratic default
# ks/2 |s − s_d|² rather than the floating formation potential of eq. (36).
system: wmr_formation4_gap
description: Four non-uniform WMRs through a 0.7 m gap to a square formation (Lee & Lui 2017, Sec. V-C, with obstacles).
parameters:
  m:  {value: 1.0, unit: kg, description: mass}
  Ic: {value: 0.1, unit: kg m^2, description: moment of inertia about the centre of mass}
  d:  {value: 0.1, unit: m, description: distance from the wheel-axle centre to the centre of mass}
  c:  {value: 0.1, unit: m, description: half the distance between the wheels}
  rw: {value: 0.0325, unit: m, description: wheel radius}
agents:
  count: 4
  parameters:                    # the paper's (m_i, I_i, d_i) triples
    m:  [1, 2, 0.5, 1.1]
    Ic: [0.1, 0.4, 0.075, 0.2]
    d:  [0.1, 0.25, 0.12, 0.075]
coordinates:
  s: [x, y]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + m*d*dtheta*(cos(theta)*dy - sin(theta)*dx) + (Ic + m*d^2)/2*dtheta^2
constraints:
  - sin(theta)*dx - cos(theta)*dy
actuation:
  inputs: [u_right, u_left]
  tau:
    x: cos(theta)*(u_right + u_left)/rw
    y: sin(theta)*(u_right + u_left)/rw
    theta: c*(u_right - u_left)/rw
  actuators:                     # as systems/wmr_formation4.yaml: 0.92 N m at stall per wheel
    u_right: {gear_ratio: 18.75, stall_torque: 0.049, no_load_speed: 1047}
    u_left: {gear_ratio: 18.75, stall_torque: 0.049, no_load_speed: 1047}
control:
  target: {x: [1.5, 2.5, 2.5, 1.5], y: [-0.5, -0.5, 0.5, 0.5], theta: 0}
  obstacles:
    position: [x, y]
    robot_radius: 0.1
    separation: 0.3
    gain: 0.05
    sharpness: 30
    workspace: [[-3, 3], [-2, 2]]
    polygons:
      - vertices: [[-0.1, -2.5], [0.1, -2.5], [0.1, -0.35], [-0.1, -0.35]]
      - vertices: [[-0.1, 0.35], [0.1, 0.35], [0.1, 2.5], [-0.1, 2.5]]
  gains: {ks: 1, bs: 5, kp: 5, kd: 2.45, w: 3}
  pbvc:
    profile: {theta: w*t}
    stop: {kappa: 1e-3, phi: 0.02}
  pbsc:
    switching: [{theta: pi/4}, {theta: 3*pi/4}]
    eps_r: 0.1
    stop: {kappa: 1e-3, phi: 0.02}
simulation:
  q0: {x: [-2.5, -1.5, -1.5, -2.5], y: [-0.5, -0.5, 0.5, 0.5], theta: [0, 0, 0, 0]}
  dq0: zero
  t_final: 120
  dt: 1e-3
