# Finding (mutant explore-2 of tests/bad_input/specs/singular_inertia.yaml): cos(theta)^1000000 in a
# constraint row; pcdgen analyze still runs after 10 s (issue 11, item 4: resource bounds).
# Expected: a located error naming the exponent limit, exit 1.
# Bad input: phi has no kinetic energy, so M is singular
system: coin
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
coordinates:
  s: [x, y, phi]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + Ih/2*dtheta^2
constraints:
  - "dx - rho*cos(theta)^1000000*dphi"
  - dy - rho*sin(theta)*dphi
