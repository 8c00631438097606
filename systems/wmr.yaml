# One differential-drive wheeled mobile robot (paper Fig. 8, eq. 34-35): (x, y) is the geometric
# centre between the wheels, the centre of mass lies a distance d ahead of it along the heading.
system: wmr
description: Differential-drive wheeled mobile robot with centre-of-mass offset d (Lee & Lui 2017, Fig. 8).
parameters:
  m:  {value: 1.0, unit: kg, description: mass}
  Ic: {value: 0.1, unit: kg m^2, description: moment of inertia about the centre of mass}
  d:  {value: 0.1, unit: m, description: distance from the wheel-axle centre to the centre of mass}
  c:  {value: 0.1, unit: m, description: half the distance between the wheels}
  rw: {value: 0.0325, unit: m, description: wheel radius}
coordinates:
  s: [x, y]
  r: [theta]
units: {x: m, y: m, u_right: N m, u_left: N m}   # theta is an angle: rad
# eq. (34): M = [[m, 0, -m d sinθ], [0, m, m d cosθ], [-m d sinθ, m d cosθ, Ic + m d²]]
kinetic_energy: m/2*(dx^2 + dy^2) + m*d*dtheta*(cos(theta)*dy - sin(theta)*dx) + (Ic + m*d^2)/2*dtheta^2
constraints:
  - sin(theta)*dx - cos(theta)*dy      # no side slip
actuation:
  inputs: [u_right, u_left]           # wheel torques
  tau:
    x: cos(theta)*(u_right + u_left)/rw
    y: sin(theta)*(u_right + u_left)/rw
    theta: c*(u_right - u_left)/rw
control:
  target: {x: 0, y: 0, theta: 0}
  potential: ks/2*(x^2 + y^2)
  gains: {ks: 10, bs: 4, kp: 20, kd: 8, w: 1.5}
  pbvc:
    profile: {theta: w*t}
    stop: {kappa: 1e-3, phi: 0.01}
  pbsc:
    switching: [{theta: pi/4}, {theta: 3*pi/4}]
    stop: {kappa: 1e-3, phi: 0.01}
simulation: {q0: {x: 1, y: 1, theta: 0}, dq0: zero, t_final: 20, dt: 1e-3}
# `pcdgen simulate --plant mujoco`: MuJoCo's contacts instead of the exact constraint (docs/physics.md).
plant:
  mjcf: mjcf/wmr.xml
  joints: {x: base_x, y: base_y, theta: base_yaw}
  actuators: {u_right: right_motor, u_left: left_motor}
  friction: 0.8
  slip_geoms: [wheel_right_tyre, wheel_left_tyre]

# Traction (runtime/pcdgen/traction.hpp): rubber wheels on a hard floor, μ = 0.8. The normal force
# is the robot's static load: the centre of mass lies d ahead of the axle and the caster a = 0.1 m
# ahead of it (systems/mjcf/wmr.xml), so moments about the axle give the caster m g d/(d + a) and
# each wheel N = m g a/(2(d + a)) = 2.45 N (g = 9.81 m/s²; half of m g/2, which would need d = 0).
# Accelerating moves load between wheels and caster, which the check does not count;
# tests/mujoco/wmr_static_normals_test.cpp holds MuJoCo's settled contact forces to N. Each wheel transmits its
# torque as a longitudinal force u/rw and half of the no-side-slip force λ1 (the constraint row is
# a unit vector across the heading, so λ1 is the axle's lateral force; equal shares are assumed,
# the split between two wheels on one axle being statically indeterminate).
traction:
  mu: 0.8
  contacts:
    right: {normal: m*9.81*0.1/(2*(d + 0.1)), force: [u_right/rw, lambda1/2]}
    left: {normal: m*9.81*0.1/(2*(d + 0.1)), force: [u_left/rw, lambda1/2]}
