# The obstacles section of the report with a polygon (tests/report/report_format_keys_test.cpp).
system: coin_obstacle_polygon
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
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
control:
  target: {x: 0, y: 0, phi: 0, theta: 0}
  gains: {ks: 1, bs: 1, kp: 1, kd: 1}
  obstacles:
    position: [x, y]
    robot_radius: 0.1
    gain: 0.1
    workspace: [[-1, 3], [-2, 2]]
    polygons:
      - vertices: [[1, -0.3], [1.4, -0.3], [1.4, 0.3], [1, 0.3]]
