# Bad input: the goal formation puts robots 1 and 2 0.25 m apart, within the separation 0.3 m
system: pair
parameters: {m: 3.0, Ic: 0.03, d: 0.05, c: 0.1, rw: 0.03}
agents: {count: 3}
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
control:
  target: {theta: 0}
  potential:
    formation: {graph: ring, gain: 1, position: [x, y], offsets: [[0, 0], [0.25, 0], [0, 0.5]]}
  obstacles:
    position: [x, y]
    workspace: [[-2, 2], [-2, 2]]
    separation: 0.3
