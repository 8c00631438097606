# Bad input (issue 26): 3 rows of degree 2 (only) in 4 shape coordinates on 5 s
system: null_space_too_large_degree2
parameters: {m: 2.0}
coordinates:
  s: [x1, x2, x3, x4, x5]
  r: [a, b, c, d]
kinetic_energy: m/2*(dx1^2 + dx2^2 + dx3^2 + dx4^2 + dx5^2 + da^2 + db^2 + dc^2 + dd^2)
constraints:
  - (1 - 2*c - 2*a^2 - b^2 - b*d)*dx1 + (1 + 2*a^2 + 2*c + d^2 - b*d)*dx2 + (2 + b - c - d^2 - 2*b*d)*dx3 + (2 + b*c - 2*b - 2*a*c + a*d)*dx4 + (2 + a*b + 3*a*d + d - 2*b*c)*dx5
  - (1 + 3*a + b - b*c + c^2)*dx1 + (1 - d^2 - 2*c - c - c^2)*dx2 + (1 - a*d - 2*a + 3*c^2 - 2*a*d)*dx3 + (3 + c + 3*c^2 + 2*b*c + 3*c*d)*dx4 + (1 + c - 2*c + 2*b*d + c)*dx5
  - (2 + 2*a*b + 3*d + 3*a + c)*dx1 + (3 + 2*a*c - 2*b*d + 3*c*d - d^2)*dx2 + (1 - b + b*d + c^2 + 2*c)*dx3 + (1 + 2*a - 2*d - 2*a - b)*dx4 + (3 + 3*a - 2*a^2 + 3*c - 2*a*c)*dx5
