// The single WMR's MJCF (systems/mjcf/wmr.xml) against its spec: kinetic energy on the
// constraint, and the wheels' slip in free motion. The MJCF's wheels have mass; the spec's do not.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pcdgen/mujoco_simulation.hpp"
#include "pcdgen/simulator_options.hpp"
#include "wmr/wmr.hpp"

namespace {
using Model = pcdgen_sys_wmr::Model;
using pcdgen::Vec;

pcdgen::MujocoPlantSpec wmr_plant() {
  pcdgen::MujocoPlantSpec s;
  s.mjcf = PCDGEN_SOURCE_DIR "/systems/mjcf/wmr.xml";
  s.joints = {{"x", "base_x"}, {"y", "base_y"}, {"theta", "base_yaw"}};
  s.actuators = {{"u_right", "right_motor"}, {"u_left", "left_motor"}};
  s.slip_geoms = {"wheel_right_tyre", "wheel_left_tyre"};
  return s;
}

// Places the wheels at the rates that roll without slipping at forward speed v and yaw rate w:
// the right wheel (at −c along the axle) moves at v + c w, the left at v − c w.
void roll_wheels(pcdgen::MujocoPlant<Model>& plant, const Model::Params& P, double v, double w) {
  const mjModel* m = plant.model();
  mjData* d = plant.data();
  const int right = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "wheel_right_joint")];
  const int left = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "wheel_left_joint")];
  d->qvel[right] = (v + P.p_c * w) / P.p_rw;
  d->qvel[left] = (v - P.p_c * w) / P.p_rw;
}

// eq. (34): T = m/2 (ẋ² + ẏ²) + m d θ̇ (cos θ ẏ − sin θ ẋ) + (Ic + m d²)/2 θ̇², plus the MJCF's wheel
// spin ½ Iw (ωr² + ωl²) with Iw read from the MJCF.
TEST(MujocoWmr, KineticEnergyEqualsTheSpecsPlusTheWheelsSpin) {
  pcdgen::MujocoPlant<Model> plant;
  ASSERT_EQ(plant.load(wmr_plant()), "");
  const Model::Params P;
  const mjModel* m = plant.model();
  const double Iw = m->body_inertia[3 * mj_name2id(m, mjOBJ_BODY, "wheel_right") + 1];
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-2, 2), position(-3, 3);
  for (int k = 0; k < 50; ++k) {
    const double theta = angle(rng), v = rate(rng), w = rate(rng);
    Vec<3> q, dq;
    q << position(rng), position(rng), theta;
    dq << v * std::cos(theta), v * std::sin(theta), w;
    plant.set_state(q, dq);
    roll_wheels(plant, P, v, w);
    const double spec = P.p_m / 2 * (dq(0) * dq(0) + dq(1) * dq(1)) +
                        P.p_m * P.p_d * w * (std::cos(theta) * dq(1) - std::sin(theta) * dq(0)) +
                        (P.p_Ic + P.p_m * P.p_d * P.p_d) / 2 * w * w;
    const double wr = (v + P.p_c * w) / P.p_rw, wl = (v - P.p_c * w) / P.p_rw;
    const double expected = spec + Iw / 2 * (wr * wr + wl * wl);
    EXPECT_NEAR(plant.kinetic_energy(), expected, 1e-10 * (1 + expected)) << "sample " << k;
    // The spin is the only difference, and it is small: Iw/rw² = 5e-4 kg against m = 1 kg.
    EXPECT_LT(Iw / 2 * (wr * wr + wl * wl), 5e-3 * spec + 1e-12);
  }
}

// Free motion from a rolling state: the lateral slip sin θ ẋ − cos θ ẏ stays within 1 % of the
// speed (measured 4.7e-3 m/s at 0.5 m/s), and energy is kept within the soft contact's creep.
TEST(MujocoWmr, FreeMotionKeepsTheWheelsRolling) {
  pcdgen::MujocoPlant<Model> plant;
  ASSERT_EQ(plant.load(wmr_plant()), "");
  const Model::Params P;
  Vec<3> q, dq;
  const double theta = 0.4, v = 0.5, w = 1.0;
  q << 0, 0, theta;
  dq << v * std::cos(theta), v * std::sin(theta), w;
  plant.settle(q, dq, 0.5);
  roll_wheels(plant, P, v, w);
  const double energy0 = plant.kinetic_energy();
  double worst = 0;
  for (int k = 0; k < 3000; ++k) {
    plant.step();
    plant.read(q, dq);
    worst = std::max(worst, std::abs(std::sin(q(2)) * dq(0) - std::cos(q(2)) * dq(1)));
  }
  EXPECT_LT(worst, 1e-2 * v);
  EXPECT_GT(worst, 0.0);
  // The offset centre of mass trades yaw rate for speed (m v̇ = m d θ̇²): θ̇ falls, the speed rises.
  EXPECT_LT(dq(2), 0.5 * w);
  EXPECT_GT(std::hypot(dq(0), dq(1)), v);
  EXPECT_NEAR(plant.kinetic_energy(), energy0, 0.05 * energy0);
}

struct NullLog {
  void header() const {}
  template <class Row>
  void row(const Row&) const {}
};

pcdgen::MujocoSummary run_on_mujoco(pcdgen::Controller controller, double friction) {
  auto plant = std::make_unique<pcdgen::MujocoPlant<Model>>();
  pcdgen::MujocoPlantSpec s = wmr_plant();
  s.friction = friction;
  EXPECT_EQ(plant->load(s), "");
  pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Model>();
  c.settings.controller = controller;
  const Model::Params P;
  Model::Gains G;
  Model::controller_gains(G, pcdgen::gain_set(controller));
  Vec<3> q0, dq0;
  Model::initial_state(P, G, q0, dq0);
  return pcdgen::mujoco_simulate<Model>(P, G, q0, dq0, c.settings, *plant, NullLog{});
}

// The WMR's controllers fail on MuJoCo at μ = 0.8 (docs/physics.md): the spec's robot has no
// torque limit, and the commanded wheel torques (hundreds of N m) exceed what friction transmits
// (μ N rw ≈ 0.08 N m per wheel), so a wheel of 5e-7 kg m² spins up until MuJoCo's acceleration is
// unstable and mj_step resets the state to the model's initial one, here the target. Such a run is
// a fault, never a convergence.
TEST(MujocoWmr, AnUnstableMujocoRunIsAFaultNotAConvergence) {
  const pcdgen::MujocoSummary r = run_on_mujoco(pcdgen::Controller::pbvc, 0.8);
  ASSERT_EQ(r.error, "");
  EXPECT_TRUE(r.unstable);
  EXPECT_FALSE(r.run.converged);
  EXPECT_EQ(r.run.fault, pcdgen::status_non_finite);
  EXPECT_LT(r.run.t_end, 20.0);
  EXPECT_GT(r.traction_samples, 0);     // the friction cone was reached before
  EXPECT_GT(r.run.error_s_final, 1.0);  // the last state read, not MuJoCo's reset
}
}  // namespace
