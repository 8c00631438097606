# Bad input (issue 26): 3 dense rows of degree 4 in 4 shape coordinates on 5 s; the basis judge's sum of squared minors (degree 48) ran for the whole 600 s budget
system: null_space_too_large
parameters: {m: 2.0}
coordinates:
  s: [x1, x2, x3, x4, x5]
  r: [a, b, c, d]
kinetic_energy: m/2*(dx1^2 + dx2^2 + dx3^2 + dx4^2 + dx5^2 + da^2 + db^2 + dc^2 + dd^2)
constraints:
  - (2 - 2*b^2*d^2 - 2*a*d + 3*a^2 - 2*a^2*b*d + b + 2*d + 3*b^2*c*d)*dx1 + (1 + a*c^2*d + 3*a*c + d + a^2*d + a*b - a*b*d^2 + 3*a*c^2)*dx2 + (1 - b + 2*a + b^2*d^2 - 2*b*d - d - a*c - 2*a*b^2)*dx3 + (2 - 2*a + 2*c*d + a*c*d + b - 2*a*c + 3*b^2*d^2 + 2*b*c)*dx4 + (3 + 2*b^2 - a^3*d + c + 2*c^2*d^2 - 2*a*b + 2*a*b^2*c + c)*dx5
  - (2 - a^2 + 2*a*b*c + 3*c*d - 2*a^2 - a^2*c - 2*d + a*b*c)*dx1 + (1 - a*b*c + 3*d + a^2*d^2 - a + a + 3*c*d^3 - a)*dx2 + (2 - 2*d + a*d - 2*a*c^3 + 2*b*c - b*c^2*d + 2*b^3*d - 2*b^3)*dx3 + (2 + 3*a + 3*a*d - b*d^2 - 2*a*c^2*d + a*c^2 + 3*b - a*b^2*c)*dx4 + (1 + d + a*b^2 - a*b*d - 2*b + 2*b*c*d + 2*d - d^2)*dx5
  - (1 + b*c^2*d + b + 2*a*c^3 + a^2*d + 3*a*b*c*d + a*b^2*c - d^2)*dx1 + (3 + c*d - 2*c^2 - b*c - 2*b*d^2 - 2*a - 2*a^3*d - b)*dx2 + (1 - 2*b*c*d^2 - b*c*d^2 - 2*a*b*d - 2*c + 2*a + 2*a*b + 3*b*c*d)*dx3 + (1 - c + 2*a*b*d^2 - 2*b^2 - 2*b*c + 2*b^2*c + 2*b + 2*a*c)*dx4 + (2 + b^2*d^2 + b - 2*a*c^2 - 2*a*d + a - 2*a*b^3 + 2*b*c)*dx5
