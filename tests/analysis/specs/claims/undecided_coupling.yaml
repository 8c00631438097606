# A WMR whose s-r coupling is sqrt(l)*sqrt(l + 1) - sqrt(l^2 + l): identically zero for l > 0, but
# the exact zero test cannot see it (the two square roots are independent atoms for it), and it
# vanishes at every rational point, so no witness of β ≠ 0 exists either: Lemma 1 is "not decided".
system: undecided_coupling
parameters:
  m: {value: 1.0, unit: kg, description: mass}
  Ic: {value: 0.1, unit: kg m^2, description: yaw inertia}
coordinates:
  s: [x, y]
  r: [theta, l]
kinetic_energy: m/2*(dx^2 + dy^2) + (sqrt(l)*sqrt(l + 1) - sqrt(l^2 + l))*dx*dtheta + Ic/2*dtheta^2 + m/2*dl^2
constraints:
  - sin(theta)*dx - cos(theta)*dy
bounds:
  l: [1, 2]
