# Bad input (issue 26): 1 row of degree 4 in 4 shape coordinates on 5 s: a 4-column basis
system: null_space_too_large_one_row
parameters: {m: 2.0}
coordinates:
  s: [x1, x2, x3, x4, x5]
  r: [a, b, c, d]
kinetic_energy: m/2*(dx1^2 + dx2^2 + dx3^2 + dx4^2 + dx5^2 + da^2 + db^2 + dc^2 + dd^2)
constraints:
  - (2 + 2*a^3*c - 2*b + d - b + a^3*b - 2*a^2*b^2)*dx1 + (2 - a*c - 2*a*b + 3*a - 2*b - c^2*d^2 + 3*b^2)*dx2 + (1 - 2*c*d^2 + 3*a - 2*b^2*c*d - a - 2*c^2*d - 2*a^2*c*d)*dx3 + (3 + c - 2*a*c^2*d - a*b*d + b*c + 2*a*b*d^2 - b*c^2*d)*dx4 + (3 - b^2*d + b^2 + 2*d - 2*c^2 + c*d - 2*a*b*d)*dx5
