# Knife edge whose blade is geared to half the shape angle: no side slip across the direction
# (cos(theta/2), sin(theta/2)), written with integer multiples of theta only. Multiplied by
# 2 sin(theta/2) and by the positive factor (2 + cos theta), the row is
# (2 + cos theta)*((cos theta - 1) dx + sin theta dy): both coefficients vanish at theta = 0 only.
system: half_angle_knife
description: Half-angle geared knife edge; the constraint row vanishes at theta = 0 (common zero of two trig minors).
parameters:
  m:  {value: 1.5, unit: kg, description: mass}
  Ih: {value: 0.2, unit: kg m^2, description: steering inertia}
coordinates:
  s: [x, y]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + Ih/2*dtheta^2
constraints:
  - (2 + cos(theta))*((cos(theta) - 1)*dx + sin(theta)*dy)
actuation:
  inputs: [u_push, u_steer]
  tau: {x: u_push, theta: u_steer}
bounds:
  theta: [-pi, pi]
