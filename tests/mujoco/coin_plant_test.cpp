// The vertical coin's MJCF (systems/mjcf/vertical_coin.xml) against its spec, and the generated
// controllers on MuJoCo: no constraint is imposed but the contact's friction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pcdgen/mujoco_simulation.hpp"
#include "pcdgen/simulator_options.hpp"
#include "vertical_coin/vertical_coin.hpp"

namespace {
using Model = pcdgen_sys_vertical_coin::Model;
using pcdgen::Vec;

struct NullLog {
  void header() const {}
  template <class Row>
  void row(const Row&) const {}
};

// The spec's plant block for the coin, as systems/vertical_coin.yaml states it.
pcdgen::MujocoPlantSpec coin_plant(double friction = 0) {
  pcdgen::MujocoPlantSpec s;
  s.mjcf = PCDGEN_SOURCE_DIR "/systems/mjcf/vertical_coin.xml";
  s.joints = {{"x", "coin_x"}, {"y", "coin_y"}, {"phi", "coin_roll"}, {"theta", "coin_yaw"}};
  s.actuators = {{"u_roll", "roll_motor"}, {"u_steer", "steer_motor"}};
  s.slip_geoms = {"rim"};
  s.friction = friction;
  return s;
}

// T(q, q̇) of the spec: m/2 (ẋ² + ẏ²) + J/2 φ̇² + Ih/2 θ̇², from its parameters.
double spec_kinetic_energy(const Model::Params& P, const Vec<4>& dq) {
  return P.p_m / 2 * (dq(0) * dq(0) + dq(1) * dq(1)) + P.p_J / 2 * dq(2) * dq(2) + P.p_Ih / 2 * dq(3) * dq(3);
}

// A velocity that rolls without slipping at heading theta: ẋ = ρ cos θ φ̇, ẏ = ρ sin θ φ̇.
Vec<4> rolling_velocity(const Model::Params& P, double theta, double dphi, double dtheta) {
  Vec<4> dq;
  dq << P.p_rho * std::cos(theta) * dphi, P.p_rho * std::sin(theta) * dphi, dphi, dtheta;
  return dq;
}

TEST(MujocoCoin, KineticEnergyEqualsTheSpecsOnTheConstraint) {
  pcdgen::MujocoPlant<Model> plant;
  ASSERT_EQ(plant.load(coin_plant()), "");
  const Model::Params P;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-3, 3), position(-5, 5);
  for (int k = 0; k < 50; ++k) {
    Vec<4> q;
    q << position(rng), position(rng), angle(rng), angle(rng);
    const Vec<4> dq = rolling_velocity(P, q(3), rate(rng), rate(rng));
    plant.set_state(q, dq);
    const double expected = spec_kinetic_energy(P, dq);
    // Also against the generated inertia, ½ q̇ᵀ M(q) q̇: the three must agree.
    pcdgen::Mat<4, 4> M;
    Model::inertia(P, q, M);
    EXPECT_NEAR(0.5 * dq.dot(M * dq), expected, 1e-12 * (1 + expected));
    EXPECT_NEAR(plant.kinetic_energy(), expected, 1e-10 * (1 + expected)) << "sample " << k;
  }
}

// Free motion (no command) from a rolling state: the contact's friction alone keeps ẋ = ρ cos θ φ̇,
// ẏ = ρ sin θ φ̇. MuJoCo's soft contact lets the point creep; measured 4.8e-3 m/s at ρφ̇ = 1 m/s.
TEST(MujocoCoin, FreeRollingStaysOnTheConstraint) {
  pcdgen::MujocoPlant<Model> plant;
  ASSERT_EQ(plant.load(coin_plant()), "");
  const Model::Params P;
  Vec<4> q;
  q << 0, 0, 0, 0.3;
  const Vec<4> dq = rolling_velocity(P, q(3), 1.0, 0.5);
  plant.settle(q, dq, 0.5);
  double worst = 0, worst_slip = 0;
  Vec<4> qk, dqk;
  for (int k = 0; k < 5000; ++k) {
    plant.step();
    plant.read(qk, dqk);
    const double r1 = dqk(0) - P.p_rho * std::cos(qk(3)) * dqk(2), r2 = dqk(1) - P.p_rho * std::sin(qk(3)) * dqk(2);
    worst = std::max(worst, std::hypot(r1, r2));
    worst_slip = std::max(worst_slip, plant.contacts().slip);
  }
  EXPECT_LT(worst, 1e-2);  // 1 % of the rolling speed
  EXPECT_GT(worst, 0.0);   // the residual is MuJoCo's, not imposed
  // The contact point's velocity is the same slip, measured at the contact.
  EXPECT_NEAR(worst_slip, worst, 0.2 * worst);
  // The heading rate is free (no torsional friction) and the rolling rate nearly kept.
  EXPECT_NEAR(dqk(3), 0.5, 1e-3);
  EXPECT_NEAR(dqk(2), 1.0, 2e-2);
}

pcdgen::MujocoSummary run_on_mujoco(pcdgen::Controller controller, double friction) {
  auto plant = std::make_unique<pcdgen::MujocoPlant<Model>>();
  EXPECT_EQ(plant->load(coin_plant(friction)), "");
  pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Model>();
  c.settings.controller = controller;
  const Model::Params P;
  Model::Gains G;
  Model::controller_gains(G, pcdgen::gain_set(controller));
  Vec<4> q0, dq0;
  Model::initial_state(P, G, q0, dq0);
  return pcdgen::mujoco_simulate<Model>(P, G, q0, dq0, c.settings, *plant, NullLog{});
}

// At μ = 0.8 the commands stay within traction (the rolling force 2u/3.5 ≤ 11.4 N < μ m g =
// 15.7 N): both controllers stop, in the level set their stopping rule certifies (ϕs ≤ stop_phi,
// 10 % for the creep of the soft contact after the stop), with the shape at its target.
TEST(MujocoCoin, PbvcAndPbscConvergeAtFriction08) {
  for (const auto controller : {pcdgen::Controller::pbvc, pcdgen::Controller::pbsc}) {
    const pcdgen::MujocoSummary r = run_on_mujoco(controller, 0.8);
    ASSERT_EQ(r.error, "");
    const char* name = controller == pcdgen::Controller::pbvc ? "pbvc" : "pbsc";
    EXPECT_TRUE(r.run.t_stop >= 0) << name;
    EXPECT_LT(r.run.phi_s_final, 1.1 * r.run.stop_phi) << name;
    EXPECT_LT(r.run.error_r_max, 1e-3) << name;
    EXPECT_LT(r.traction_peak, 0.99) << name;
    EXPECT_EQ(r.no_contact_samples, 0) << name;
    std::printf(
        "%s mu 0.8: phi_s %.4g t_stop %.3f e_s %.4g e_r %.4g slip peak %.4g frac %.4g traction %.3f resid %.4g\n", name,
        r.run.phi_s_final, r.run.t_stop, r.run.error_s_final, r.run.error_r_max, r.slip_peak, r.slip_fraction,
        r.traction_peak, r.run.max_constraint_residual);
  }
}

// At μ = 0.1 (μ m g = 1.96 N against up to 11.4 N asked) the coin slips: the figure is not always 0.
TEST(MujocoCoin, LowFrictionSlips) {
  const pcdgen::MujocoSummary r = run_on_mujoco(pcdgen::Controller::pbvc, 0.1);
  ASSERT_EQ(r.error, "");
  EXPECT_GT(r.slip_peak, 0.1);
  EXPECT_GT(r.slip_fraction, 0.0);
  EXPECT_GT(r.traction_peak, 0.99);
  EXPECT_GT(r.run.max_constraint_residual, 0.1);
  std::printf("pbvc mu 0.1: t_stop %.3f e_s %.4g slip peak %.4g frac %.4g traction %.3f resid %.4g\n", r.run.t_stop,
              r.run.error_s_final, r.slip_peak, r.slip_fraction, r.traction_peak, r.run.max_constraint_residual);
}
}  // namespace
