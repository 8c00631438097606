# Bad input (issue 26): rational coefficients: each row is cleared of its denominators first
system: null_space_too_large_rational
parameters: {m: 2.0}
coordinates:
  s: [x1, x2, x3, x4, x5]
  r: [a, b, c, d]
kinetic_energy: m/2*(dx1^2 + dx2^2 + dx3^2 + dx4^2 + dx5^2 + da^2 + db^2 + dc^2 + dd^2)
constraints:
  - (3 + a*c + d)*dx1 + (3 + 3*a*c - d)*dx2 + (3 - 2*a*b*c - 2*a*c*d)*dx3 + (1 + 3*c*d + c)*dx4 + ((1 + b*c*d + 2*a*b*c)/(3 - a*c + a*b*c))*dx5
  - (2 + 2*b*d + 2*a*b^2)*dx1 + (1 + c^3 - b*c*d)*dx2 + (3 - b - a*d^2)*dx3 + (1 + d^3 + c*d^2)*dx4 + ((3 - b + 3*b*d)/(1 + a*c^2 + 2*c*d))*dx5
  - (3 + 3*d^2 + 3*d^3)*dx1 + (1 - c*d + 3*b*d)*dx2 + (3 - 2*c*d - a*b*c)*dx3 + (3 - b + a*c^2)*dx4 + ((2 - 2*b + 2*a*d)/(3 - d + 2*c))*dx5
