# Formation stabilization of four non-uniform differential-drive robots (paper Sec. V-C, Fig. 9-10).
# Each agent is the robot of wmr.yaml; stacked as s = [x1; y1; ...; x4; y4], r = [theta1 ... theta4].
system: wmr_formation4
description: Four non-uniform WMRs stabilised to a square formation over a ring graph (Lee & Lui 2017, Sec. V-C).
parameters:   # uncertain: the true value lies within ±60 % (Sec. IV-D controllers, docs/robustness.md)
  m:  {value: 1.0, unit: kg, description: mass, uncertain: 0.6}
  Ic: {value: 0.1, unit: kg m^2, description: moment of inertia about the centre of mass, uncertain: 0.6}
  d:  {value: 0.1, unit: m, description: distance from the wheel-axle centre to the centre of mass}
  c:  {value: 0.1, unit: m, description: half the distance between the wheels}
  rw: {value: 0.0325, unit: m, description: wheel radius}
agents:
  count: 4
  parameters:                    # the paper's (m_i, I_i, d_i) triples
    m:  [1, 2, 0.5, 1.1]
    Ic: [0.1, 0.4, 0.075, 0.2]
    d:  [0.1, 0.25, 0.12, 0.075]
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
  # Each wheel: a Pololu 37D 12 V brushed motor (item 4750: 10 000 rpm no-load, 0.5 kg cm stall)
  # behind an 18.75:1 gearbox, as the paper's small robots: at most 0.92 N m at the wheel, 0 N m at
  # 56 rad/s (1.8 m/s on the 3.25 cm wheels).
  # The DC-motor model instead of this envelope (braking by back-EMF above the no-load speed): add
  # `stall_current: 5.5, current_limit: 5.5` to each entry (the datasheet's 5.5 A stall at 12 V, a
  # driver limited to it); docs/physics.md, "DC-motor electrics", has what it changes.
  actuators:
    u_right: {gear_ratio: 18.75, stall_torque: 0.049, no_load_speed: 1047}
    u_left: {gear_ratio: 18.75, stall_torque: 0.049, no_load_speed: 1047}
control:
  target: {theta: 0}             # positions float: only the formation shape is specified
  potential:
    formation:
      graph: ring
      gain: ks
      position: [x, y]
      offsets: [[0, 0], [1, 0], [1, 1], [0, 1]]   # a unit square
  gains: {ks: 5, bs: 5, kp: 5, kd: 2.45, w: 3}   # the untuned defaults (the paper has ks = 200); each controller's own below
  pbvc:
    # PBVC's own gains, tuned under the traction-limited command (traction.command_margin below):
    # pcdgen tune systems/wmr_formation4.yaml --controller pbvc --evaluations 150 --runs 6 --workers 2 --free ks w bs kp kd --range ks=0.5:10 w=0.3:5 bs=0.5:15 kp=0.05:10 kd=0.05:5 --budget 900 --fragment out/tune/wmr_formation4-pbvc.yaml --report out/tune/wmr_formation4-pbvc.md --log out/tune/wmr_formation4-pbvc.json
    gains: {ks: 9.521967241, w: 1.803867586, bs: 7.813251204, kp: 0.2795249101, kd: 0.9081040059}
    profile: {theta: w*t}        # θ_o(t) = ω t, the same for every agent
    stop: {kappa: 1e-3, phi: 0.0009521967241}   # the paper's certified set scaled with ks (ε/ks = 1e-4)
  pbsc:
    # PBSC's own gains, δm and switching set, tuned under the traction-limited command in two
    # searches: first pcdgen tune systems/wmr_formation4.yaml --controller pbsc --evaluations 150 --runs 6 --workers 2 --range ks=1:15 bs=0.2:4 kp=0.02:3 kd=0.05:3 --switching-candidates 4 --budget 1200 (every gain free from the untuned defaults, over design's first four
    # D-optimal sets: the first, below, was the only one with a setting that stops); its gains with
    # δm back at the default D/4 were faster at the p90 (14.57 s fresh against the search's 17.03 s
    # at δm = 0.105 D), and from there pcdgen tune systems/wmr_formation4.yaml --controller pbsc --evaluations 100 --runs 6 --workers 2 --factor 1.5 --range ks=1:3 --budget 900 --fragment out/tune/wmr_formation4-pbsc.yaml --report out/tune/wmr_formation4-pbsc.md --log out/tune/wmr_formation4-pbsc.json
    gains: {ks: 1.952344508, bs: 3.520847219, kp: 2.369859268, kd: 0.8005061419}
    switching:
      - {theta1: 0.6366003525, theta2: 0.6366003525, theta3: 0.6366003525, theta4: 0.6366003525}
      - {theta1: 2.207396679, theta2: 2.207396679, theta3: 2.20739668, theta4: 2.207396679}
    # εv: from Theorem 3 and Lemma 2 at generation (D of the manifolds, σ(bs), Hs)
    delta_m: 0.002317055916
    eps_r: 0.1
    stop: {kappa: 1e-3, phi: 0.0001952344508}   # the paper's certified set scaled with ks (ε/ks = 1e-4)
simulation:
  q0: {x: [0.3, 1.8, 1.5, -0.6], y: [-0.5, 0.2, 1.9, 1.2], theta: [0, 0.5, -0.4, 1.0]}
  dq0: zero
  t_final: 30
  dt: 1e-3
# Traction (runtime/pcdgen/traction.hpp), written for one robot and stacked like the rest of the
# spec (reported as right1, left1, right2, …): rubber wheels on a hard floor, μ = 0.8. The normal
# force is the robot's static load: the centre of mass lies d ahead of the axle and the caster
# a = 0.1 m ahead of it (d + a ahead of the axle; scripts/mjcf_wmr_team.py builds the MJCF so), so
# moments about the axle give the caster m g d/(d + a), and the wheels, equal by symmetry, share
# the rest: N = m g a/(2(d + a)) per wheel (g = 9.81 m/s²):
# robots 1-4 2.453 N; 2.803 N; 1.115 N; 3.083 N (50, 29, 45, 57 % of m g/2).
# (N = m g/2 would need the centre of mass over the axle, d = 0: no robot of this spec.) It is the
# static load; accelerating moves load between the wheels and the caster (the centre of mass lies
# at the axle's height rw), which the check does not count. tests/mujoco/wmr_static_normals_test.cpp
# holds MuJoCo's settled contact forces to these values.
# Each wheel transmits its torque as a longitudinal force u/rw and half of the robot's
# no-side-slip force λ1 (a unit row across the heading: the axle's lateral force; equal shares
# are assumed, the split between two wheels on one axle being statically indeterminate).
traction:
  # The controller's traction-limited command (ControlLoop::Config::traction_margin): a command
  # needing more than 0.95 μN at a wheel is scaled (the s-loop's share kept whole), so that no
  # wheel slips at these light loads (μN rw ≈ 0.03–0.07 N m against the motors' 0.92 N m); both
  # controllers were tuned with it on.
  command_margin: 0.95
  mu: 0.8
  contacts:
    right: {normal: m*9.81*0.1/(2*(d + 0.1)), force: [u_right/rw, lambda1/2]}
    left: {normal: m*9.81*0.1/(2*(d + 0.1)), force: [u_left/rw, lambda1/2]}

# `pcdgen simulate --plant mujoco`: MuJoCo's contacts instead of the exact constraint
# (docs/physics.md); the MJCF is written by scripts/mjcf_wmr_team.py formation4 from this spec's parameters.
plant:
  mjcf: mjcf/wmr_formation4.xml
  joints: {x1: r1_x, y1: r1_y, x2: r2_x, y2: r2_y, x3: r3_x, y3: r3_y, x4: r4_x, y4: r4_y,
           theta1: r1_yaw, theta2: r2_yaw, theta3: r3_yaw, theta4: r4_yaw}
  actuators: {u_right1: r1_right_motor, u_left1: r1_left_motor,
             u_right2: r2_right_motor, u_left2: r2_left_motor,
             u_right3: r3_right_motor, u_left3: r3_left_motor,
             u_right4: r4_right_motor, u_left4: r4_left_motor}
  friction: 0.8
  slip_geoms: [r1_wheel_right_tyre, r1_wheel_left_tyre,
               r2_wheel_right_tyre, r2_wheel_left_tyre,
               r3_wheel_right_tyre, r3_wheel_left_tyre,
               r4_wheel_right_tyre, r4_wheel_left_tyre]
