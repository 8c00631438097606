# A cart (x, y on a rail tilted by dy = l dx) with an arm on a turntable: the arm's coupling to
# the cart is written through the arm's absolute angle psi + theta, as a spec author would, so
# the entry (cos(psi + theta)*sin(theta) - cos(theta)*sin(psi + theta))*l*ma is -l*ma*sin(psi),
# and ma*l^2*(cos(psi + theta)^2 + sin(psi + theta)^2) is the constant ma*l^2: M2ᵀDs prints as
# -l*ma*sin(psi) and det M is free of theta.
system: constant_in_disguise
description: Cart with an arm whose inertia entries are written through psi + theta.
parameters:
  mc: {value: 3.0, unit: kg, description: cart mass}
  ma: {value: 0.5, unit: kg, description: arm mass}
  l:  {value: 0.4, unit: m, description: arm length}
  It: {value: 0.2, unit: kg m^2, description: table inertia}
coordinates:
  s: [x, y]
  r: [psi, theta]
inertia_matrix:
  - [mc + ma, 0, (cos(psi + theta)*sin(theta) - cos(theta)*sin(psi + theta))*l*ma, 0]
  - [0, mc + ma, 0, 0]
  - [(cos(psi + theta)*sin(theta) - cos(theta)*sin(psi + theta))*l*ma, 0, ma*l^2*(cos(psi + theta)^2 + sin(psi + theta)^2), 0]
  - [0, 0, 0, It]
constraints:
  - dy - l*dx
actuation:
  inputs: [u_cart, u_arm, u_table]
  tau: {x: u_cart, psi: u_arm, theta: u_table}
bounds:
  psi: [-pi, pi]
  theta: [-pi, pi]
