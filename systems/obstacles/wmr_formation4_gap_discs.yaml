# The gap of wmr_formation4_gap.yaml with the wall written differently (docs/obstacles.md): the
# opening's sides are two discs of radius 1 m, tangent to x = ±0.35 at y = 0, so each robot's
# straight pull toward its goal (x = ±0.5) meets a curved face that slopes toward the opening instead
# of the flat face that held the polygon wall's robots in minima; two bars 0.2 m thick continue the
# wall from |x| = 2.2 m to 3.5 m, past the workspace, so no robot can go around it. The opening is
# still 0.7 m at its narrowest (y = 0), narrower than the 1 m formation; all else is that spec's.
system: wmr_formation4_gap_discs
description: Four non-uniform WMRs moving a unit-square formation through a 0.7 m gap between two discs, 0.3 m apart.
parameters:
  m:  {value: 1.0, unit: kg, description: mass}
  Ic: {value: 0.1, unit: kg m^2, description: moment of inertia about the centre of mass}
  d:  {value: 0.1, unit: m, description: distance from the wheel-axle centre to the centre of mass}
  c:  {value: 0.1, unit: m, description: half the distance between the wheels}
  rw: {value: 0.0325, unit: m, description: wheel radius}
agents:
  count: 4
  parameters:
    m:  [1, 2, 0.5, 1.1]
    Ic: [0.1, 0.4, 0.075, 0.2]
    d:  [0.1, 0.25, 0.12, 0.075]
coordinates:
  s: [x, y]
  r: [theta]
units: {x: m, y: m, u_right: N m, u_left: N m}
kinetic_energy: m/2*(dx^2 + dy^2) + m*d*dtheta*(cos(theta)*dy - sin(theta)*dx) + (Ic + m*d^2)/2*dtheta^2
constraints:
  - sin(theta)*dx - cos(theta)*dy
actuation:
  inputs: [u_right, u_left]
  tau:
    x: cos(theta)*(u_right + u_left)/rw
    y: sin(theta)*(u_right + u_left)/rw
    theta: c*(u_right - u_left)/rw
  # The wheel motors of systems/wmr_formation4.yaml: at most 0.92 N m at the wheel.
  actuators:
    u_right: {gear_ratio: 18.75, stall_torque: 0.049, no_load_speed: 1047}
    u_left: {gear_ratio: 18.75, stall_torque: 0.049, no_load_speed: 1047}
control:
  target: {x: [-0.5, 0.5, 0.5, -0.5], y: [1, 1, 2, 2], theta: 0}   # the unit square above the wall
  obstacles:
    position: [x, y]
    robot_radius: 0.1
    separation: 0.3
    gain: 0.1
    sharpness: 20
    workspace: [[-3, 3], [-3, 3]]
    discs:                     # the opening's sides: |x| < 0.35 free at y = 0
      - {center: [-1.35, 0], radius: 1.0}
      - {center: [1.35, 0], radius: 1.0}
    polygons:                  # the wall beyond the discs, 0.2 m thick along y = 0
      - vertices: [[-3.5, -0.1], [-2.2, -0.1], [-2.2, 0.1], [-3.5, 0.1]]
      - vertices: [[2.2, -0.1], [3.5, -0.1], [3.5, 0.1], [2.2, 0.1]]
  gains: {ks: 5, bs: 5, kp: 5, kd: 2.45, w: 3}   # systems/wmr_formation4.yaml's
  pbvc:
    profile: {theta: w*t}
    stop: {kappa: 1e-3, phi: 5e-4}
  pbsc:
    switching: [{theta: pi/4}, {theta: 3*pi/4}]
    eps_r: 0.1
    stop: {kappa: 1e-3, phi: 5e-4}
simulation:
  q0: {x: [-0.5, 0.5, 0.5, -0.5], y: [-2, -2, -1, -1], theta: [1.57, 1.57, 1.57, 1.57]}   # the square below the wall, facing it
  dq0: zero
  t_final: 60
  dt: 1e-3
