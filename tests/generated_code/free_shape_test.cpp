// A shape coordinate the goal leaves free (tests/generated_code/specs/free/coin_rotor.yaml: the
// vertical coin with a rotor psi on its axle, control.free: [psi], generated at build time). psi
// enters neither M nor As, so with kp = 0 only the damping acts on it: Jr ψ̈ = −kd ψ̇ with the
// torque held over each step h (the spec controls at every step). Per step ψ̇ shrinks by
// (1 − kd·h/Jr) and ψ advances ψ̇·h·(1 − kd·h/(2Jr)), so from (ψ0, ψ̇0) it ends at
// ψ0 + ψ̇0·(Jr/kd)·(1 − kd·h/(2Jr)) (the continuous ψ0 + ψ̇0·Jr/kd less the hold's lag), written
// out here. The coin still stops, and its shape error is θ's alone.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <pcdgen/simulator_main.hpp>

#include "coin_rotor/coin_rotor.hpp"

namespace {

using Model = pcdgen_sys_coin_rotor::Model;

struct LastRow {
  pcdgen::SampleRow<Model>* last;
  void header() const {}
  void row(const pcdgen::SampleRow<Model>& r) const { *last = r; }
};

struct Run {
  pcdgen::SimulationSummary summary;
  pcdgen::SampleRow<Model> last;
  Model::Gains gains;
};

Run run(pcdgen::Controller controller) {
  const Model::Params P;
  Run r;
  Model::controller_gains(r.gains, controller == pcdgen::Controller::pbvc ? 0 : 1);
  pcdgen::SimulationSettings s;
  s.controller = controller;
  s.t_final = Model::default_t_final;
  s.dt = Model::default_dt;
  s.control_period = 0;  // every step, as the spec
  s.pbsc = r.gains.pbsc_thresholds;
  pcdgen::State<Model> x;
  EXPECT_TRUE(pcdgen::initial_state<Model>(P, r.gains, x));
  r.summary = pcdgen::simulate<Model>(P, r.gains, x, s, LastRow{&r.last});
  return r;
}

TEST(FreeShape, TheGeneratedHeaderMarksPsiFreeWithNoStiffness) {
  ASSERT_EQ(Model::nr, 2);
  EXPECT_FALSE(Model::r_free[0]);  // theta
  EXPECT_TRUE(Model::r_free[1]);   // psi
  for (int k : {0, 1}) {
    Model::Gains G;
    Model::controller_gains(G, k);
    EXPECT_EQ(G.kp[1], 0.0) << "controller " << k;
    EXPECT_GT(G.kp[0], 0.0) << "controller " << k;
  }
}

void expect_free_rotor(const Run& r, double theta_target) {
  ASSERT_EQ(r.summary.status, pcdgen::status_ok);
  EXPECT_TRUE(r.summary.converged);
  EXPECT_GT(r.summary.t_stop, 0.0);
  const double psi0 = 2, dpsi0 = 3, Jr = 0.05, kd = r.gains.kd[1], h = Model::default_dt;
  const double psi = r.last.q(Model::ns + 1);
  EXPECT_NEAR(psi, psi0 + dpsi0 * (Jr / kd) * (1 - kd * h / (2 * Jr)), 1e-9) << "psi was regulated, or not damped";
  // The shape error is θ's alone (wrapped): ψ, far from its default target 0, is not in it.
  const double theta = r.last.q(Model::ns);
  const double e = std::remainder(theta - theta_target, 2 * std::numbers::pi);
  EXPECT_NEAR(r.summary.error_r_max, std::abs(e), 1e-12);
  EXPECT_LT(r.summary.error_r_max, 0.2);
}

TEST(FreeShape, PbvcStopsWithThePsiTheDampingLeaves) {
  expect_free_rotor(run(pcdgen::Controller::pbvc), std::numbers::pi / 4);
}
TEST(FreeShape, PbscStopsWithThePsiTheDampingLeaves) {
  expect_free_rotor(run(pcdgen::Controller::pbsc), std::numbers::pi / 3);
}

}  // namespace
