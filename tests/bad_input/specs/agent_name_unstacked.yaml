# Bad input: the potential of a two-agent spec uses the per-agent mass m, whose stacked names are
# m1 and m2 (and the coordinates x1, x2, ...)
system: pair
parameters: {m: 1.0, Ic: 0.1, rw: 0.05, c: 0.2}
agents: {count: 2, parameters: {m: [1, 2]}}
coordinates: {s: [x, y], r: [theta]}
kinetic_energy: m/2*(dx^2 + dy^2) + Ic/2*dtheta^2
constraints: [sin(theta)*dx - cos(theta)*dy]
actuation:
  inputs: [u_right, u_left]
  tau: {x: cos(theta)*(u_right + u_left)/rw, y: sin(theta)*(u_right + u_left)/rw, theta: c*(u_right - u_left)/rw}
control:
  target: {theta: 0}
  potential: ks*m*(x1^2 + y1^2 + x2^2 + y2^2)
  gains: {ks: 5, bs: 5, kp: 5, kd: 2.45}
