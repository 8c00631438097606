# The 3-robot experiment of Sec. V-D (Fig. 11-13) with the identified parameters: agent 1 is the
# large robot, agents 2 and 3 the small ones; an upside-down isosceles triangle over a ring graph.
system: wmr_experiment3
description: One large and two small WMRs (identified parameters) forming an upside-down isosceles triangle (Lee & Lui 2017, Sec. V-D).
parameters:
  m:  {value: 3.48, unit: kg, description: mass}
  Ic: {value: 0.0332, unit: kg m^2, description: moment of inertia about the centre of mass}
  d:  {value: 0.055, unit: m, description: distance from the wheel-axle centre to the centre of mass}
  c:  {value: 0.100, unit: m, description: half the distance between the wheels}
  rw: {value: 0.0325, unit: m, description: wheel radius}
agents:
  count: 3
  parameters:
    m:  [4.74, 3.48, 3.48]
    Ic: [0.114, 0.0332, 0.0332]
    c:  [0.135, 0.100, 0.100]
    d:  [0.100, 0.055, 0.055]
coordinates:
  s: [x, y]
  r: [theta]
units: {x: m, y: m, u_right: N m, u_left: N m}   # per robot; theta is an angle: rad
kinetic_energy: m/2*(dx^2 + dy^2) + m*d*dtheta*(cos(theta)*dy - sin(theta)*dx) + (Ic + m*d^2)/2*dtheta^2
constraints:
  - sin(theta)*dx - cos(theta)*dy
actuation:
  inputs: [u_right, u_left]
  tau:
    x: cos(theta)*(u_right + u_left)/rw
    y: sin(theta)*(u_right + u_left)/rw
    theta: c*(u_right - u_left)/rw
  # Wheels: Pololu 37D 12 V brushed motors (item 4750: 10 000 rpm no-load, 0.5 kg cm stall) behind
  # the paper's gearboxes, 51:1 on the large robot (2.5 N m stall, 20.5 rad/s no-load at the
  # wheel) and 18:1 on the small ones (0.88 N m, 58 rad/s).
  # The DC-motor model instead of this envelope: add `stall_current: 5.5, current_limit: 5.5` to
  # each entry (docs/physics.md, "DC-motor electrics").
  actuators:
    u_right: {gear_ratio: 18, stall_torque: 0.049, no_load_speed: 1047}
    u_left: {gear_ratio: 18, stall_torque: 0.049, no_load_speed: 1047}
    u_right1: {gear_ratio: 51, stall_torque: 0.049, no_load_speed: 1047}
    u_left1: {gear_ratio: 51, stall_torque: 0.049, no_load_speed: 1047}
control:
  target: {theta: 0}
  potential:
    formation:
      graph: ring
      gain: ks
      position: [x, y]
      offsets: [[0, -0.4], [-0.3, 0.2], [0.3, 0.2]]   # apex (agent 1) below the other two
  gains: {ks: 65, bs: 60, kp: 8, kd: 2.2, w: 3}     # the untuned defaults (ks the paper's PBVC one); each controller's own below
  pbvc:
    # PBVC's own gains, tuned under the traction-limited command (traction.command_margin below):
    # pcdgen tune systems/wmr_experiment3.yaml --controller pbvc --evaluations 60 --runs 6 --workers 2 --free ks w bs kp kd --max-limited-fraction 0.06 --max-traction-fraction 0 --budget 1500 --fragment out/tune/wmr_experiment3-pbvc.yaml --report out/tune/wmr_experiment3-pbvc.md --log out/tune/wmr_experiment3-pbvc.json
    gains: {ks: 93.67170124, w: 2.115721067, bs: 68.33388247, kp: 2.666666667, kd: 1.206074555}
    profile: {theta: w*t}
    stop: {kappa: 1e-3, phi: 0.01441103096}   # the paper's certified set scaled with ks (ϕs ≤ 0.01 at ks = 65)
  pbsc:
    # PBSC's own gains and δm, tuned under the traction-limited command (traction.command_margin
    # below), from the spec's ks = 75, bs = 60, kp = 8, kd = 2.2: pcdgen tune systems/wmr_experiment3.yaml --controller pbsc --evaluations 100 --runs 6 --workers 2 --range kp=0.2:1.2 kd=0.3:2 bs=0.3:2 --max-limited-fraction 0.06 --max-traction-fraction 0 --budget 1500 --fragment out/tune/wmr_experiment3-pbsc.yaml --report out/tune/wmr_experiment3-pbsc.md --log out/tune/wmr_experiment3-pbsc.json
    gains: {ks: 96.69503721, bs: 114.9122982, kp: 9.6, kd: 1.556280744}
    switching: [{theta: pi/4}, {theta: 3*pi/4}]
    # εv: from Theorem 3 and Lemma 2 at generation (D of the manifolds, σ(bs), Hs)
    delta_m: 0.004125673631
    eps_r: 0.1
    stop: {kappa: 1e-3, phi: 0.01289267163}   # the paper's certified set scaled with ks (ϕs ≤ 0.01 at ks = 75)
simulation:
  q0: {x: [0.0, -0.8, 0.7], y: [0.6, -0.3, -0.5], theta: [0, 0, 0]}
  dq0: zero
  t_final: 40
  dt: 2.5e-4               # 15 integration steps per 240 Hz control sample
  control_rate: 240        # the experiment's control loop, zero-order hold
  realism:                 # the effects of Sec. V-D (docs/results.md explains the choices)
    parameter_spread: 0.1  # plant parameters within ±10% of the nominal ones the controller uses
    noise_s: 1.0e-4        # motion capture: 0.1 mm position noise (1 σ) ...
    noise_r: 1.745e-3      # ... and 0.1° heading noise
    quantum_s: 1.0e-4      # poses reported in 0.1 mm ...
    quantum_r: 1.745e-4    # ... and 0.01° steps
    velocity_filter_hz: 20 # velocities: differentiated poses through a 20 Hz first-order low-pass
    u_max: 1.5             # wheel-torque saturation [N m]
    coulomb: 0.02          # Coulomb friction at each wheel [N m]
# Traction (runtime/pcdgen/traction.hpp), written for one robot and stacked like the rest of the
# spec (reported as right1, left1, right2, …): rubber wheels on a hard floor, μ = 0.8. The normal
# force is the robot's static load: the centre of mass lies d ahead of the axle and the caster
# a = 0.1 m ahead of it (d + a ahead of the axle; scripts/mjcf_wmr_team.py builds the MJCF so), so
# moments about the axle give the caster m g d/(d + a), and the wheels, equal by symmetry, share
# the rest: N = m g a/(2(d + a)) per wheel (g = 9.81 m/s²):
# robots 1-3 11.625 N; 11.013 N; 11.013 N (50, 65, 65 % of m g/2).
# (N = m g/2 would need the centre of mass over the axle, d = 0: no robot of this spec.) It is the
# static load; accelerating moves load between the wheels and the caster (the centre of mass lies
# at the axle's height rw), which the check does not count. tests/mujoco/wmr_static_normals_test.cpp
# holds MuJoCo's settled contact forces to these values.
# Each wheel transmits its torque as a longitudinal force u/rw and half of the robot's
# no-side-slip force λ1 (a unit row across the heading: the axle's lateral force; equal shares
# are assumed, the split between two wheels on one axle being statically indeterminate).
traction:
  # The controller's traction-limited command (ControlLoop::Config::traction_margin) at 0.75 μN:
  # the controller computes N and the wheel force with nominal parameters, the plant's are within
  # ±10 % (realism.parameter_spread): at 0.95 one of 6 Monte Carlo runs of the PBSC needed 1.13 μN
  # at the plant, at 0.9 every candidate of a PBSC search had a run beyond μN, at 0.75 the worst
  # of 12 runs needed 0.94 μN. Both controllers were tuned with it on.
  command_margin: 0.75
  mu: 0.8
  contacts:
    right: {normal: m*9.81*0.1/(2*(d + 0.1)), force: [u_right/rw, lambda1/2]}
    left: {normal: m*9.81*0.1/(2*(d + 0.1)), force: [u_left/rw, lambda1/2]}

# `pcdgen simulate --plant mujoco`: MuJoCo's contacts instead of the exact constraint
# (docs/physics.md); the MJCF is written by scripts/mjcf_wmr_team.py experiment3 from this spec's parameters.
plant:
  mjcf: mjcf/wmr_experiment3.xml
  joints: {x1: r1_x, y1: r1_y, x2: r2_x, y2: r2_y, x3: r3_x, y3: r3_y,
           theta1: r1_yaw, theta2: r2_yaw, theta3: r3_yaw}
  actuators: {u_right1: r1_right_motor, u_left1: r1_left_motor,
             u_right2: r2_right_motor, u_left2: r2_left_motor,
             u_right3: r3_right_motor, u_left3: r3_left_motor}
  friction: 0.8
  slip_geoms: [r1_wheel_right_tyre, r1_wheel_left_tyre,
               r2_wheel_right_tyre, r2_wheel_left_tyre,
               r3_wheel_right_tyre, r3_wheel_left_tyre]
