// Each controller's own bs, kp, kd (control.pbvc.gains, control.pbsc.gains; docs/spec-format.md):
// coin_own_gains.yaml gives PBVC its own bs and kp (kp one per shape coordinate) and PBSC its own
// kd; coin_shared_gains.yaml has PBVC's values in control.gains and gives PBSC its values as its
// own. The generated controller_gains() sets each controller's values for every coordinate, and
// each controller's closed loop is the same in both specs: two generations of one controller, one
// from an override and one from the shared block, to round-off.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <pcdgen/simulation.hpp>
#include <vector>

#include "coin_own_gains/coin_own_gains.hpp"
#include "coin_shared_gains/coin_shared_gains.hpp"

namespace {

using Own = pcdgen_sys_coin_own_gains::Model;
using Shared = pcdgen_sys_coin_shared_gains::Model;

// The spec's numbers (the inputs of the test, written here from the two YAML files).
constexpr std::array<double, 1> pbvc_bs = {6}, pbsc_bs = {10};
constexpr std::array<double, 2> pbvc_kp = {9, 7}, pbsc_kp = {5, 5}, pbvc_kd = {2.4, 2.4}, pbsc_kd = {3.5, 3.5};

template <class Model>
typename Model::Gains gains(int controller) {
  typename Model::Gains G;
  Model::controller_gains(G, controller);
  return G;
}

template <class Gains>
void expect_gains(const Gains& G, const std::array<double, 1>& bs, const std::array<double, 2>& kp,
                  const std::array<double, 2>& kd) {
  EXPECT_EQ(G.bs[0], bs[0]);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(G.kp[i], kp[i]) << "kp entry " << i;
    EXPECT_EQ(G.kd[i], kd[i]) << "kd entry " << i;
  }
}

TEST(own_gains, ControllerGainsAreEachControllersOwn) {
  expect_gains(gains<Own>(0), pbvc_bs, pbvc_kp, pbvc_kd);
  expect_gains(gains<Own>(1), pbsc_bs, pbsc_kp, pbsc_kd);
  expect_gains(gains<Shared>(0), pbvc_bs, pbvc_kp, pbvc_kd);
  expect_gains(gains<Shared>(1), pbsc_bs, pbsc_kp, pbsc_kd);
  // The defaults are control.gains' (what a program that calls no controller_gains() runs with).
  const Own::Gains own_defaults;
  expect_gains(own_defaults, pbsc_bs, pbsc_kp, pbvc_kd);
  const Shared::Gains shared_defaults;
  expect_gains(shared_defaults, pbvc_bs, pbvc_kp, pbvc_kd);
}

// Every logged state of a run.
template <class Model>
struct Trajectory {
  mutable std::vector<std::array<double, 2 * Model::n>> rows;
  void header() const {}
  template <class Row>
  void row(const Row& r) const {
    std::array<double, 2 * Model::n> x{};
    for (int i = 0; i < Model::n; ++i) x[i] = r.q(i), x[Model::n + i] = r.dq(i);
    rows.push_back(x);
  }
};

template <class Model>
std::pair<pcdgen::SimulationSummary, Trajectory<Model>> run(pcdgen::Controller controller) {
  const typename Model::Params P;
  const typename Model::Gains G = gains<Model>(pcdgen::gain_set(controller));
  pcdgen::SimulationSettings s;
  s.controller = controller;
  s.t_final = Model::default_t_final;
  s.dt = Model::default_dt;
  s.control_period = 1.0 / Model::default_control_rate;
  s.pbsc = G.pbsc_thresholds;
  pcdgen::State<Model> x;
  pcdgen::Vec<Model::n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  x.v.setZero();
  Trajectory<Model> log;
  const pcdgen::SimulationSummary summary = pcdgen::simulate<Model>(P, G, x, s, log);
  return {summary, log};
}

void expect_same_run(pcdgen::Controller controller) {
  const auto [own_summary, own] = run<Own>(controller);
  const auto [shared_summary, shared] = run<Shared>(controller);
  ASSERT_GT(own.rows.size(), 100u);
  ASSERT_EQ(own.rows.size(), shared.rows.size());
  EXPECT_EQ(own_summary.converged, shared_summary.converged);
  EXPECT_EQ(own_summary.status, shared_summary.status);
  EXPECT_NEAR(own_summary.t_stop, shared_summary.t_stop, 1e-12);
  double worst = 0;
  for (std::size_t k = 0; k < own.rows.size(); ++k)
    for (std::size_t i = 0; i < own.rows[k].size(); ++i)
      worst = std::max(worst, std::abs(own.rows[k][i] - shared.rows[k][i]) / (1 + std::abs(shared.rows[k][i])));
  EXPECT_LE(worst, 1e-12);
}

TEST(own_gains, PbvcWithItsOwnGainsRunsAsWithThemShared) { expect_same_run(pcdgen::Controller::pbvc); }
TEST(own_gains, PbscWithItsOwnGainsRunsAsWithThemShared) { expect_same_run(pcdgen::Controller::pbsc); }

// The gains matter: PBVC and PBSC of one spec differ (else the two tests above could not fail).
TEST(own_gains, TheControllersGainsDiffer) {
  const auto [pbvc_summary, pbvc] = run<Own>(pcdgen::Controller::pbvc);
  Own::Gains swapped = gains<Own>(0);
  swapped.kp = gains<Own>(1).kp;
  const Own::Params P;
  pcdgen::SimulationSettings s;
  s.controller = pcdgen::Controller::pbvc;
  s.t_final = Own::default_t_final;
  s.dt = Own::default_dt;
  s.control_period = 1.0 / Own::default_control_rate;
  pcdgen::State<Own> x;
  pcdgen::Vec<Own::n> dq0;
  Own::initial_state(P, swapped, x.q, dq0);
  x.v.setZero();
  Trajectory<Own> other;
  pcdgen::simulate<Own>(P, swapped, x, s, other);
  ASSERT_EQ(other.rows.size() > 10 && pbvc.rows.size() > 10, true);
  EXPECT_GT(std::abs(other.rows[10][3] - pbvc.rows[10][3]), 1e-9);  // θ after 10 samples
}

}  // namespace
