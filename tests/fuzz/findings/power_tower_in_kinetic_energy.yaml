# Finding (mutant explore-2 of tests/bad_input/specs/empty_null_space.yaml): a power tower 2^9^9^9
# in the kinetic energy; pcdgen analyze still runs after 20 s (issue 11, item 4: resource bounds).
# Expected: a located error naming the exponent limit, exit 1.
# Bad input: three independent constraint rows on three s coordinates
system: coin
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
coordinates:
  s: [x, y, phi]
  r: [theta]
kinetic_energy: "m/2*(dx^2^9^9^9 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2"
constraints:
  - dx - rho*cos(theta)*dphi
  - dphi
  - dy - rho*sin(theta)*dphi
