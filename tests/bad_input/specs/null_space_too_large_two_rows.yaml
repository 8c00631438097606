# Bad input (issue 26): 2 rows of degree 4 in 4 shape coordinates on 5 s: minors of degree 24, squared
system: null_space_too_large_two_rows
parameters: {m: 2.0}
coordinates:
  s: [x1, x2, x3, x4, x5]
  r: [a, b, c, d]
kinetic_energy: m/2*(dx1^2 + dx2^2 + dx3^2 + dx4^2 + dx5^2 + da^2 + db^2 + dc^2 + dd^2)
constraints:
  - (1 + c + 2*a*b*c - 2*d^2 - 2*a*c*d)*dx1 + (1 + 3*b*c*d^2 - 2*b^2 + b*c + 2*b*d^2)*dx2 + (3 - 2*c^2*d + 2*b*c*d^2 - c*d^2 - 2*b^2*c*d)*dx3 + (3 + 3*c^3*d + 2*a^2*c^2 + 2*a - 2*c)*dx4 + (3 + 2*b + 3*a*b - a + 3*a*b^2)*dx5
  - (1 + a + c + 3*b^2 - 2*d)*dx1 + (3 + a*b + a*c^2 - c - c)*dx2 + (2 - 2*b*d + a^2*d + 2*b*c^2*d + 3*a*b*d)*dx3 + (3 + a*b^2 + 2*d + 2*b + 2*a^2*b*c)*dx4 + (3 - 2*c^2*d - 2*b + a^2*b*d + 2*a)*dx5
