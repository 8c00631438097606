# Bad input: a byte that is not UTF-8 (0xFF) in a description
system: utf
description: bad ÿ byte
parameters: {m: 1}
coordinates: {s: [x1, x2], r: [th]}
kinetic_energy: m/2*(dx1^2 + dx2^2 + dth^2)
constraints: [dx1 - cos(th)*dx2]
