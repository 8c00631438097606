// The MJCF of the 4-robot formation and of the 3-robot experiment (systems/mjcf/wmr_formation4.xml,
// wmr_experiment3.xml, written by scripts/mjcf_wmr_team.py) against their specs: each robot's
// kinetic energy on the constraint, and the formation's closed loops on MuJoCo (docs/physics.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <unistd.h>

#include "pcdgen/mujoco_simulation.hpp"
#include "pcdgen/simulator_options.hpp"
#include "wmr_experiment3/wmr_experiment3.hpp"
#include "wmr_formation4/wmr_formation4.hpp"

namespace {
using Formation = pcdgen_sys_wmr_formation4::Model;
using Experiment = pcdgen_sys_wmr_experiment3::Model;
using pcdgen::Vec;

// The plant blocks of the specs, written out: robot i's joints r<i>_x, r<i>_y, r<i>_yaw, its
// motors r<i>_right_motor, r<i>_left_motor and its tyres.
pcdgen::MujocoPlantSpec team_plant(const std::string& mjcf, int agents) {
  pcdgen::MujocoPlantSpec s;
  s.mjcf = PCDGEN_SOURCE_DIR "/systems/mjcf/" + mjcf;
  for (int i = 1; i <= agents; ++i) {
    const std::string k = std::to_string(i), r = "r" + k;
    s.joints.push_back({"x" + k, r + "_x"});
    s.joints.push_back({"y" + k, r + "_y"});
    s.joints.push_back({"theta" + k, r + "_yaw"});
    s.actuators.push_back({"u_right" + k, r + "_right_motor"});
    s.actuators.push_back({"u_left" + k, r + "_left_motor"});
    s.slip_geoms.push_back(r + "_wheel_right_tyre");
    s.slip_geoms.push_back(r + "_wheel_left_tyre");
  }
  return s;
}

double half_axle(const Formation::Params& P, int) { return P.p_c; }
double half_axle(const Experiment::Params& P, int i) { return P.p_c[i]; }

// eq. (34) for each robot, T_i = m/2 (ẋ² + ẏ²) + m d θ̇ (cos θ ẏ − sin θ ẋ) + (Ic + m d²)/2 θ̇², plus
// the MJCF's wheel spin ½ Iw (ωr² + ωl²), Iw read from the MJCF, on random states that roll
// without slipping (the right wheel at −c moves at v + c θ̇, the left at v − c θ̇).
template <class Model>
void expect_kinetic_energy(const pcdgen::MujocoPlantSpec& spec, unsigned seed) {
  constexpr int N = Model::nr;  // one heading per robot
  pcdgen::MujocoPlant<Model> plant;
  ASSERT_EQ(plant.load(spec), "");
  const typename Model::Params P;
  const mjModel* m = plant.model();
  mjData* d = plant.data();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-2, 2), position(-3, 3);
  for (int sample = 0; sample < 50; ++sample) {
    Vec<Model::n> q, dq;
    double expected = 0, spin = 0;
    std::array<double, N> wr{}, wl{};
    for (int i = 0; i < N; ++i) {
      const double theta = angle(rng), v = rate(rng), w = rate(rng);
      q(2 * i) = position(rng), q(2 * i + 1) = position(rng), q(2 * N + i) = theta;
      dq(2 * i) = v * std::cos(theta), dq(2 * i + 1) = v * std::sin(theta), dq(2 * N + i) = w;
      const double mi = P.p_m[i], di = P.p_d[i], Ici = P.p_Ic[i], ci = half_axle(P, i);
      expected += mi / 2 * v * v + mi * di * w * (std::cos(theta) * dq(2 * i + 1) - std::sin(theta) * dq(2 * i)) +
                  (Ici + mi * di * di) / 2 * w * w;
      wr[i] = (v + ci * w) / P.p_rw, wl[i] = (v - ci * w) / P.p_rw;
    }
    plant.set_state(q, dq);
    for (int i = 0; i < N; ++i) {
      const std::string r = "r" + std::to_string(i + 1);
      const int right = mj_name2id(m, mjOBJ_JOINT, (r + "_wheel_right_joint").c_str());
      const int left = mj_name2id(m, mjOBJ_JOINT, (r + "_wheel_left_joint").c_str());
      ASSERT_GE(right, 0);
      ASSERT_GE(left, 0);
      d->qvel[m->jnt_dofadr[right]] = wr[i];
      d->qvel[m->jnt_dofadr[left]] = wl[i];
      const double Iw = m->body_inertia[3 * mj_name2id(m, mjOBJ_BODY, (r + "_wheel_right").c_str()) + 1];
      spin += Iw / 2 * (wr[i] * wr[i] + wl[i] * wl[i]);
    }
    EXPECT_NEAR(plant.kinetic_energy(), expected + spin, 1e-10 * (1 + expected)) << "sample " << sample;
    // The spin is the only difference, and small: Iw/rw² = 5e-4 kg against m ≥ 0.5 kg.
    EXPECT_LT(spin, 1e-2 * expected + 1e-12);
  }
}

TEST(MujocoTeam, FormationKineticEnergyEqualsTheSpecsPlusTheWheelsSpin) {
  expect_kinetic_energy<Formation>(team_plant("wmr_formation4.xml", 4), 21);
}

TEST(MujocoTeam, ExperimentKineticEnergyEqualsTheSpecsPlusTheWheelsSpin) {
  expect_kinetic_energy<Experiment>(team_plant("wmr_experiment3.xml", 3), 22);
}

// The MJCF's DC motors against the runtime's DC-motor model (two independent codes of one law):
// MujocoPlant::command sets the voltage for the commanded torque at the wheel hinge's speed, and
// MuJoCo clips the voltage to the supply and the force to the current limit; so the torque MuJoCo
// applies must be the command clipped to torque_range() of the datasheet's motor (τs = 0.049 N m,
// ω0 = 1047 rad/s, Is = current limit = 5.5 A, G = 18.75): u inside the strip, its nearer edge
// outside, braking at the no-load speed and above it.
TEST(MujocoTeam, MotorsApplyTheDcMotorModelsTorqueRangeAtTheWheelsSpeed) {
  pcdgen::MujocoPlant<Formation> plant;
  ASSERT_EQ(plant.load(team_plant("wmr_formation4.xml", 4)), "");
  const mjModel* m = plant.model();
  mjData* d = plant.data();
  pcdgen::Actuator motor;
  motor.gear_ratio = 18.75, motor.stall_torque = 0.049, motor.no_load_speed = 1047;
  motor.stall_current = 5.5, motor.current_limit = 5.5;
  const int wheel = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "r1_wheel_right_joint")];
  int checked = 0;
  for (const double omega : {-80.0, -30.0, 0.0, 20.0, 1047 / 18.75, 70.0})
    for (const double command : {-2.0, -0.5, 0.0, 0.3, 0.9, 2.0}) {
      mj_resetData(m, d);
      d->qvel[wheel] = omega;
      Vec<Formation::ni> u = Vec<Formation::ni>::Zero();
      u(0) = command;  // u_right1
      plant.command(u);
      mj_forward(m, d);
      const pcdgen::TorqueRange r = pcdgen::torque_range(motor, omega);
      EXPECT_NEAR(plant.applied(0), std::clamp(command, r.lo, r.hi), 1e-12)
          << "omega " << omega << ", command " << command;
      ++checked;
    }
  EXPECT_EQ(checked, 36);
  // At the no-load speed full forward voltage gives no torque; above it the motor brakes.
  mj_resetData(m, d);
  d->qvel[wheel] = 70.0;
  Vec<Formation::ni> u = Vec<Formation::ni>::Zero();
  u(0) = 2.0;
  plant.command(u);
  mj_forward(m, d);
  EXPECT_LT(plant.applied(0), 0.0);
}

// command() can solve only a force affine in ctrl with no activation state: an actuator with
// dynamics (a filter, an integrator) or a gain that depends on the state is refused at load, at
// the plant block's line, rather than commanded wrongly.
TEST(MujocoTeam, AnActuatorCommandCannotSolveIsRefusedAtLoad) {
  std::ifstream in(PCDGEN_SOURCE_DIR "/systems/mjcf/wmr_formation4.xml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string original = text.str();
  // The last actuator (MuJoCo wants the stateful ones last): r4_left_motor, input u_left4.
  const std::size_t gain = original.rfind("gaintype=\"fixed\"");
  ASSERT_NE(gain, std::string::npos);
  ASSERT_NE(original.find("r4_left_motor"), std::string::npos);
  ASSERT_LT(original.find("r4_left_motor"), gain);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("pcdgen-team-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const std::string& change :
       {std::string("gaintype=\"fixed\" dyntype=\"integrator\""), std::string("gaintype=\"affine\"")}) {
    std::string edited = original;
    edited.replace(gain, std::string("gaintype=\"fixed\"").size(), change);
    const std::string file = (dir / "team.xml").string();
    std::ofstream(file) << edited;
    pcdgen::MujocoPlantSpec spec = team_plant("wmr_formation4.xml", 4);
    spec.mjcf = file;
    spec.spec_file = "team.yaml";
    spec.actuators[7].line = 7, spec.actuators[7].column = 9;  // u_left4
    pcdgen::MujocoPlant<Formation> plant;
    const std::string error = plant.load(spec);
    EXPECT_NE(error.find("team.yaml:7:9: error: actuator 'r4_left_motor' is neither a motor nor a fixed-gain affine"),
              std::string::npos)
        << change << ": " << error;
  }
  std::filesystem::remove_all(dir);
}

struct NullLog {
  void header() const {}
  template <class Row>
  void row(const Row&) const {}
};

template <class Model>
pcdgen::MujocoSummary run_on_mujoco(const pcdgen::MujocoPlantSpec& spec, pcdgen::Controller controller, double friction,
                                    double traction_margin = 0, double t_final = 0) {
  auto plant = std::make_unique<pcdgen::MujocoPlant<Model>>();
  pcdgen::MujocoPlantSpec s = spec;
  s.friction = friction;
  EXPECT_EQ(plant->load(s), "");
  pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Model>();
  c.settings.controller = controller;
  c.settings.traction_margin = traction_margin;
  if (t_final > 0) c.settings.t_final = t_final;  // else the spec's
  const typename Model::Params P;
  typename Model::Gains G;
  Model::controller_gains(G, pcdgen::gain_set(controller));
  Vec<Model::n> q0, dq0;
  Model::initial_state(P, G, q0, dq0);
  return pcdgen::mujoco_simulate<Model>(P, G, q0, dq0, c.settings, *plant, NullLog{});
}

// The MJCFs' chassis rest on their three contacts (pitch and roll hinges), so a wheel carries the
// static m g a/(2(d + a)) of its caster a = 0.1 m ahead of the centre of mass, 29-65 % of m g/2
// (wmr_static_normals_test.cpp); μN rw is 0.029-0.073 N m for the formation's wheels against the
// motors' 0.92 N m. The committed specs were tuned with their traction-limited command on
// (traction.command_margin); these runs turn it off (margin 0), as a robot whose integrator left it
// out would. The formation's PBVC then still stops on MuJoCo at μ = 0.8, but its wheels slide and
// the formation drifts out of the stop set afterwards (measured: t_stop 9.05 s against 5.09 s with
// the limit, final ϕs 0.014 against the level 9.5e-4, final error 3.5 cm, slip above 0.01 m/s on
// 40 % of the samples, peak 2.5 m/s); its PBSC does not stop in the 30 s (final error 4.4, slip on
// 89 %, peak 2.3 m/s). The test asserts what is true: no run that ends in its stop set, the slip
// reported.
TEST(MujocoTeam, FormationWithoutTheTractionLimitSlipsAndDoesNotStayInItsStopSet) {
  for (const auto controller : {pcdgen::Controller::pbvc, pcdgen::Controller::pbsc}) {
    const pcdgen::MujocoSummary r = run_on_mujoco<Formation>(team_plant("wmr_formation4.xml", 4), controller, 0.8);
    ASSERT_EQ(r.error, "");
    EXPECT_FALSE(r.unstable);
    EXPECT_FALSE(r.run.converged && r.run.phi_s_final <= r.run.stop_phi);
    EXPECT_GT(r.slip_peak, 1.0);
    EXPECT_GT(r.slip_fraction, 0.2);
    EXPECT_GT(r.traction_samples, 0);
    for (const auto& in : r.run.inputs) EXPECT_LE(in.peak_u, 18.75 * 0.049 * (1 + 1e-9));  // MuJoCo's current limit
  }
}

// The experiment's heavier robots (3.5-4.7 kg, μN = 8.8-9.3 N per wheel) at μ = 0.8. Without the
// traction limit both controllers stop on MuJoCo but the robots drift on after the stop, carried
// by wheels that slipped (measured: PBVC stops at 3.95 s, PBSC at 7.78 s; final ϕs 0.25 and 0.059
// against the stop levels 0.014 and 0.013, final errors 4.2 and 2.0 cm; slip on 36 % and 45 % of
// the samples, peaks 3.1 and 2.5 m/s). With the spec's margin (0.75: its controller's N and
// wheel radius are nominal, the plant's within ±10 %) both stop and stay within 5 mm (measured:
// 3.39 s, 4.4 mm; 8.83 s, 1.0 mm), the command scaled on 5 % and 13 % of the samples; the wheels
// still slip at times (peaks 0.97 and 0.81 m/s): the check's N is the static load, and
// accelerating moves load between the wheels and the caster. Tolerances: without, stopped and
// ending outside the stop set; with, stopped, final error below 1 cm and within the stop set,
// never infeasible.
TEST(MujocoTeam, ExperimentStopsOnMujocoAndStaysOnlyWithTheTractionLimit) {
  for (const auto controller : {pcdgen::Controller::pbvc, pcdgen::Controller::pbsc}) {
    const pcdgen::MujocoSummary off = run_on_mujoco<Experiment>(team_plant("wmr_experiment3.xml", 3), controller, 0.8);
    ASSERT_EQ(off.error, "");
    EXPECT_EQ(off.substeps, 4);  // 1/960 s steps in a 240 Hz control sample
    EXPECT_FALSE(off.unstable);
    EXPECT_TRUE(off.run.converged);
    EXPECT_GT(off.run.phi_s_final, off.run.stop_phi);
    EXPECT_GT(off.slip_fraction, 0.2);
    EXPECT_GT(off.slip_peak, 1.0);
    const pcdgen::MujocoSummary on = run_on_mujoco<Experiment>(team_plant("wmr_experiment3.xml", 3), controller, 0.8,
                                                               pcdgen::model_traction_margin<Experiment>());
    ASSERT_EQ(on.error, "");
    EXPECT_FALSE(on.unstable);
    EXPECT_TRUE(on.run.converged);
    EXPECT_LT(on.run.error_final, 0.01);
    EXPECT_LE(on.run.phi_s_final, on.run.stop_phi);
    EXPECT_GT(on.run.traction_limit.scaled, 0);
    EXPECT_EQ(on.run.traction_limit.infeasible, 0);
  }
}

// The traction-limited command (ControlLoop::Config::traction_margin = 0.95, what --traction-limit
// alone gives) on the formation at μ = 0.8, with the wheels' static loads (robot 3's 0.5 kg leave
// its wheels μN rw = 0.029 N m against the motors' 0.92 N m). The s-loop's share is kept whole and
// the r-loop's scaled (the whole command only where the s-loop alone needs more), and both
// controllers stop and stay (measured with the committed tuned settings: PBVC t_stop 5.09 s, final
// error 1.8 mm, ϕs 7.4e-6 against the stop level 9.5e-4, scaled on 23 % of the samples, slip peak
// 0.69 m/s; PBSC 13.75 s, 1.6 mm, ϕs 5.3e-6 against 2.0e-4, scaled on 45 %, slip peak 0.20 m/s;
// without the option neither stays in its stop set, above). Asserted over 40 s: stopped within 2 cm and the stop level,
// scaled on some samples, never infeasible, and every applied torque within 0.95 μN rw of the strongest wheel (robot
// 4's, 0.076 N m: |u|/rw is part of the force the scale bounds).
TEST(MujocoTeam, FormationConvergesOnMujocoWithTheTractionLimit) {
  for (const auto controller : {pcdgen::Controller::pbvc, pcdgen::Controller::pbsc}) {
    const pcdgen::MujocoSummary r =
        run_on_mujoco<Formation>(team_plant("wmr_formation4.xml", 4), controller, 0.8, 0.95, 40);
    ASSERT_EQ(r.error, "");
    EXPECT_FALSE(r.unstable);
    const pcdgen::SimulationSummary& s = r.run;
    EXPECT_TRUE(s.converged);
    EXPECT_LT(s.error_final, 0.02);
    EXPECT_LE(s.phi_s_final, s.stop_phi);
    EXPECT_GT(s.traction_limit.scaled, 0);
    EXPECT_EQ(s.traction_limit.infeasible, 0);
    // The strongest wheel's μN rw (robot 4: 1.1 kg, d = 0.075 m), independent of the spec's text.
    const double strongest = 0.8 * 1.1 * 9.81 * 0.1 / (2 * (0.075 + 0.1)) * 0.0325;
    for (const auto& in : s.inputs) EXPECT_LE(in.peak_u, 0.95 * strongest * (1 + 1e-6));
  }
}
}  // namespace
