# Finding (mutant vertical_coin-074 of the corpus under ASan + UBSan): one constraint row and no control block.
# The Release build exits 0; the sanitized pcdgen aborts: UBSan 'reference binding to null pointer of
# type double' in Eigen's triangular solve, called on an empty system from the Lemma 1 numeric check
# (generator/analysis/decomposition.cpp:575, LDLT of DsᵀM1Ds). Expected under the sanitizers: exit 0 or 1, no report.
# Vertical coin (rolling disk), paper Sec. V-B, Fig. 6-7.
system: vertical_coin
description: Vertical coin rolling without slipping on a plane (Lee & Lui 2017, Sec. V-B).
parameters:
  m:   {value: 2.0, unit: kg, description: mass}
  J:   {value: 1.5, unit: kg m^2, description: rolling moment of inertia}
  Ih:  {value: 0.2, unit: kg m^2, description: heading moment of inertia (the paper's I)}
  rho: {value: 1.0, unit: m, description: rolling radius (the paper's r)}
coordinates:
  s: [x, y, phi]
  r: [theta]
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2
constraints:
  - dx - rho*cos(theta)*dphi
actuation:
  inputs: [u_roll, u_steer]
  tau: {phi: u_roll, theta: u_steer}
  # Limits assumed for a 2 kg coin of 1 m radius (docs/results.md): 20 N m rolling and steering.
 