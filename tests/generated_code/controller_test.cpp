// The deployable controller (runtime/pcdgen/controller.hpp) as a robot integrator uses it: a loop
// written here from the API and an RK4 over the generated dynamics, fed the measured q and q̇ only,
// reproduces the simulator's run sample for sample, bit for bit (the simulator is one user of the
// API); and every status of a bad measurement comes with the documented safe command.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <pcdgen/controller.hpp>
#include <pcdgen/simulation.hpp>
#include <string>
#include <vector>

#include "hopping_robot/hopping_robot.hpp"
#include "vertical_coin/vertical_coin.hpp"
#include "wmr_formation4/wmr_formation4.hpp"

namespace {

using Coin = pcdgen_sys_vertical_coin::Model;
using Formation = pcdgen_sys_wmr_formation4::Model;
using pcdgen::Controller;

// q, u and σ of one sample.
struct Sample {
  std::vector<double> values;  // q, then u
  int sigma = 0;
};

template <class Model>
Sample sample(const pcdgen::Vec<Model::n>& q, const pcdgen::Vec<Model::ni>& u, int sigma) {
  Sample s;
  s.values.assign(q.data(), q.data() + Model::n);
  s.values.insert(s.values.end(), u.data(), u.data() + Model::ni);
  s.sigma = sigma;
  return s;
}

// Bit for bit: the simulator runs the plant and this API as the loop below does (q̇ = S(q) v of the
// plant, v recovered by the controller), so nothing may differ, not even in the last bits.
bool same(const Sample& a, const Sample& b) { return a.sigma == b.sigma && a.values == b.values; }

std::string text(const Sample& s) {
  std::string out;
  char number[40];
  for (double v : s.values) out += (std::snprintf(number, sizeof number, "%.10g,", v), number);
  return out + std::to_string(s.sigma);
}

template <class Model>
struct Recorder {
  std::vector<Sample>* rows;
  void header() const {}
  void row(const pcdgen::SampleRow<Model>& r) const { rows->push_back(sample<Model>(r.q, r.c.u, r.sigma)); }
};

// The simulator's samples at the spec's settings (control at every integration step).
template <class Model>
std::vector<Sample> simulated(Controller controller, double t_final) {
  const typename Model::Params P;
  typename Model::Gains G;
  Model::controller_gains(G, pcdgen::gain_set(controller));
  pcdgen::SimulationSettings s;
  s.controller = controller;
  s.t_final = t_final;
  s.dt = Model::default_dt;
  s.pbsc = G.pbsc_thresholds;
  // The spec's traction.command_margin, as the simulator's defaults and ControlLoop::Config take it.
  s.traction_margin = pcdgen::model_traction_margin<Model>();
  pcdgen::State<Model> x;
  pcdgen::Vec<Model::n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  const auto kinematics = std::make_unique<typename Model::Kinematics>();
  x.v = pcdgen::shape_velocity<Model>(P, x.q, dq0, *kinematics);
  std::vector<Sample> rows;
  pcdgen::simulate<Model>(P, G, x, s, Recorder<Model>{&rows});
  return rows;
}

// A robot integrator's loop: the plant is an RK4 over the generated dynamics, the controller sees
// the measured q and q̇ = S(q) v, nothing else of the plant.
template <class Model>
std::vector<Sample> user_loop(Controller controller, double t_final, std::size_t& refused) {
  const typename Model::Params P;
  const double h = Model::default_dt;
  const auto loop = std::make_unique<pcdgen::ControlLoop<Model>>();
  typename pcdgen::ControlLoop<Model>::Config config;
  config.controller = controller;
  config.period = h;
  loop->configure(config);
  pcdgen::State<Model> plant;
  pcdgen::Vec<Model::n> qdot;
  Model::initial_state(P, loop->gains(), plant.q, qdot);
  const auto kinematics = std::make_unique<typename Model::Kinematics>();
  plant.v = pcdgen::shape_velocity<Model>(P, plant.q, qdot, *kinematics);
  const auto w = std::make_unique<pcdgen::Workspace<Model>>();
  EXPECT_EQ(loop->activate(0.0, plant.q, qdot), pcdgen::control_ok);
  std::vector<Sample> rows;
  const long samples = std::lround(t_final / h);
  refused = 0;
  for (long k = 0; k <= samples; ++k) {
    // The plant's terms at its state: its velocity q̇ = S v (what the sensors read), reused by the
    // first stage of its RK4 step.
    pcdgen::evaluate_terms<Model>(P, plant.q, plant.v, *w);
    pcdgen::Vec<Model::ni> u;
    const unsigned status = loop->update(k * h, plant.q, w->dq, u);
    refused += (status & pcdgen::control_refused) != 0;
    rows.push_back(sample<Model>(plant.q, u, loop->sigma()));
    if (k < samples) pcdgen::rk4_step<Model>(P, plant, u, h, *w, /*evaluated=*/true);
  }
  return rows;
}

template <class Model>
void expect_same_run(Controller controller, double t_final) {
  const std::vector<Sample> reference = simulated<Model>(controller, t_final);
  std::size_t refused = 0;
  const std::vector<Sample> mine = user_loop<Model>(controller, t_final, refused);
  EXPECT_EQ(refused, 0u);
  ASSERT_EQ(mine.size(), reference.size());
  std::size_t first = mine.size();
  for (std::size_t k = 0; k < mine.size() && first == mine.size(); ++k)
    if (!same(mine[k], reference[k])) first = k;
  const std::size_t shown = std::min(first, mine.size() - 1);
  EXPECT_EQ(first, mine.size()) << "sample " << first << ":\n  loop      " << text(mine[shown]) << "\n  simulator "
                                << text(reference[shown]);
  // Not a run that stood still: σ changed (PBSC switched, or PBVC stopped) within it.
  bool sigma_changed = false;
  for (const Sample& r : reference) sigma_changed |= r.sigma != reference.front().sigma;
  EXPECT_TRUE(sigma_changed);
}

TEST(ControlLoop, AUserLoopReproducesTheSimulatorOnTheCoinPbvc) { expect_same_run<Coin>(Controller::pbvc, 15); }
TEST(ControlLoop, AUserLoopReproducesTheSimulatorOnTheCoinPbsc) { expect_same_run<Coin>(Controller::pbsc, 25); }
TEST(ControlLoop, AUserLoopReproducesTheSimulatorOnTheFormationPbvc) {
  expect_same_run<Formation>(Controller::pbvc, 20);
}
TEST(ControlLoop, AUserLoopReproducesTheSimulatorOnTheFormationPbsc) {
  expect_same_run<Formation>(Controller::pbsc, 20);
}

// The coin at its initial state, active, one good update at t = 0.
struct CoinLoop {
  pcdgen::ControlLoop<Coin> loop;
  Coin::Params P;
  pcdgen::Vec<Coin::n> q, qdot;
  pcdgen::Vec<Coin::ni> u;
  explicit CoinLoop(pcdgen::ControlLoop<Coin>::Config config = {}) {
    loop.configure(config);
    Coin::initial_state(P, loop.gains(), q, qdot);
    EXPECT_EQ(loop.activate(0.0, q, qdot), pcdgen::control_ok);
    EXPECT_EQ(loop.update(0.0, q, qdot, u) & pcdgen::control_refused, 0u);
  }
  // The status of an update that must be refused, and that its command is zero.
  unsigned refused(double t, const pcdgen::Vec<Coin::n>& q_, const pcdgen::Vec<Coin::n>& qdot_) {
    u.setConstant(7.0);
    const unsigned status = loop.update(t, q_, qdot_, u);
    EXPECT_NE(status & pcdgen::control_refused, 0u) << pcdgen::control_status_text(status);
    EXPECT_TRUE(u.isZero(0.0)) << u.transpose();
    return status;
  }
};

TEST(ControlLoop, BadMeasurementsGiveTheirStatusAndZeroCommands) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CoinLoop c;
  pcdgen::Vec<Coin::n> q = c.q, qdot = c.qdot;
  q(0) = nan;
  EXPECT_EQ(c.refused(1e-3, q, qdot), pcdgen::control_non_finite_input);
  qdot(3) = -inf;
  EXPECT_EQ(c.refused(1e-3, c.q, qdot), pcdgen::control_non_finite_input);
  EXPECT_EQ(c.refused(nan, c.q, c.qdot), pcdgen::control_non_finite_input);
  EXPECT_EQ(c.refused(0.0, c.q, c.qdot), pcdgen::control_time_backwards);  // not after the last update
  EXPECT_EQ(c.refused(-1.0, c.q, c.qdot), pcdgen::control_time_backwards);
  EXPECT_EQ(c.refused(5.001e-3 + 1e-9, c.q, c.qdot), pcdgen::control_time_jump);  // more than 5 periods
  // A refused update leaves the clock where it was: the next good one is accepted.
  EXPECT_EQ(c.loop.update(4e-3, c.q, c.qdot, c.u) & pcdgen::control_refused, 0u);
  c.loop.deactivate();
  EXPECT_EQ(c.refused(5e-3, c.q, c.qdot), pcdgen::control_not_active);
  pcdgen::ControlLoop<Coin> fresh;
  c.u.setConstant(7.0);
  EXPECT_EQ(fresh.update(0.0, c.q, c.qdot, c.u), pcdgen::control_not_active);
  EXPECT_TRUE(c.u.isZero(0.0));
}

TEST(ControlLoop, AShapeOutsideItsBoundsIsRefused) {
  pcdgen::ControlLoop<Coin>::Config config;
  config.r_lower(0) = -1.0;
  config.r_upper(0) = 1.0;
  CoinLoop c(config);
  pcdgen::Vec<Coin::n> q = c.q;
  q(3) = 1.5;
  EXPECT_EQ(c.refused(1e-3, q, c.qdot), pcdgen::control_out_of_bounds);
  pcdgen::ControlLoop<Coin> other;
  other.configure(config);
  EXPECT_EQ(other.activate(0.0, q, c.qdot), pcdgen::control_out_of_bounds);
  EXPECT_FALSE(other.active());
}

// By default the loop takes the spec's bounds: the hopping robot's leg l ∈ [d, (1 + α) d] =
// [0.5, 1.5] m; the coin's heading θ ∈ [−π, π], an angle, so every heading passes (mod 2π).
TEST(ControlLoop, TheSpecsBoundsAreTheDefault) {
  using Hopper = pcdgen_sys_hopping_robot::Model;
  pcdgen::ControlLoop<Hopper> hopper;
  pcdgen::Vec<Hopper::n> q, qdot;
  Hopper::initial_state(Hopper::Params{}, hopper.gains(), q, qdot);
  EXPECT_EQ(hopper.config().r_lower(0), 0.5);
  EXPECT_EQ(hopper.config().r_upper(0), 1.5);
  ASSERT_EQ(hopper.activate(0.0, q, qdot), pcdgen::control_ok);
  pcdgen::Vec<Hopper::ni> u;
  for (const double l : {0.49, 1.51}) {
    q(2) = l;
    u.setConstant(7.0);
    EXPECT_EQ(hopper.update(1e-3, q, qdot, u), pcdgen::control_out_of_bounds) << l;
    EXPECT_TRUE(u.isZero(0.0));
  }
  q(2) = 1.0;
  EXPECT_EQ(hopper.update(1e-3, q, qdot, u) & pcdgen::control_refused, 0u);

  CoinLoop c;
  pcdgen::Vec<Coin::n> q_coin = c.q;
  q_coin(3) = 5.9;  // PBVC's profile turns θ past π
  EXPECT_EQ(c.loop.update(1e-3, q_coin, c.qdot, c.u) & pcdgen::control_refused, 0u);
  // A narrower range of an angle holds modulo 2π: 2π + 0.5 is 0.5.
  pcdgen::ControlLoop<Coin>::Config narrow;
  narrow.r_lower(0) = -1.0;
  narrow.r_upper(0) = 1.0;
  CoinLoop n(narrow);
  q_coin(3) = 2 * M_PI + 0.5;
  EXPECT_EQ(n.loop.update(1e-3, q_coin, n.qdot, n.u) & pcdgen::control_refused, 0u);
  q_coin(3) = -2 * M_PI - 1.5;
  EXPECT_EQ(n.refused(2e-3, q_coin, n.qdot), pcdgen::control_out_of_bounds);
}

// The status of the first update of a loop configured so, activated at the coin's initial state;
// `u` is preset to a nonzero value, so a zero command is the loop's.
unsigned first_update(const pcdgen::ControlLoop<Coin>::Config& config, pcdgen::Vec<Coin::ni>& u) {
  pcdgen::ControlLoop<Coin> loop;
  loop.configure(config);
  pcdgen::Vec<Coin::n> q, qdot;
  Coin::initial_state(config.parameters, loop.gains(), q, qdot);
  EXPECT_EQ(loop.activate(0.0, q, qdot), pcdgen::control_ok);
  u.setConstant(7.0);
  return loop.update(0.0, q, qdot, u);
}

TEST(ControlLoop, ASingularInertiaGivesNoCommand) {
  pcdgen::ControlLoop<Coin>::Config config;
  config.parameters.p_m = 0;  // Hs = m ρ² + J: zero with J
  config.parameters.p_J = 0;
  pcdgen::Vec<Coin::ni> u;
  EXPECT_EQ(first_update(config, u), pcdgen::control_singular);
  EXPECT_TRUE(u.isZero(0.0));
}

TEST(ControlLoop, ANonFiniteCommandIsNotSent) {
  pcdgen::ControlLoop<Coin>::Config config;
  config.custom_gains = true;
  config.gains.g_ks = std::numeric_limits<double>::infinity();  // ∇ϕs = ks (x, y, φ) away from 0
  pcdgen::Vec<Coin::ni> u;
  EXPECT_EQ(first_update(config, u), pcdgen::control_non_finite_command);
  EXPECT_TRUE(u.isZero(0.0));
}

// The spec limits both inputs to 20 N m: a command beyond is clipped there and reported, and the
// unclipped one stays readable.
TEST(ControlLoop, CommandsAreLimitedToTheActuatorsAndReported) {
  pcdgen::ControlLoop<Coin>::Config config;
  config.custom_gains = true;
  config.gains.bs[0] = 1e4;  // us = −bs νs − …: a large rolling speed asks for a large torque
  CoinLoop c(config);
  pcdgen::Vec<Coin::n> qdot = c.qdot;
  const double rho = c.P.p_rho, theta = c.q(3);
  qdot << rho * std::cos(theta), rho * std::sin(theta), 1.0, 0.0;  // rolling at 1 rad/s, in D(q)
  const unsigned status = c.loop.update(1e-3, c.q, qdot, c.u);
  EXPECT_EQ(status & pcdgen::control_refused, 0u);
  EXPECT_NE(status & pcdgen::control_limited, 0u);
  const double unclipped = c.loop.output().u(0);
  EXPECT_GT(std::abs(unclipped), 20.0);
  EXPECT_EQ(c.u(0), std::copysign(20.0, unclipped));
  EXPECT_TRUE(c.loop.limited(0));
  EXPECT_LE(std::abs(c.u(1)), 20.0);
}

// A q̇ off D(q) (the wheel slips sideways) is still controlled, with its residual reported: the
// least-squares v of q̇ = S v and ‖As ṡ‖ against an independent value computed here.
TEST(ControlLoop, TheMeasurementsConstraintResidualIsReported) {
  pcdgen::ControlLoop<Coin>::Config config;
  config.residual_limit = 1e-6;
  CoinLoop c(config);
  EXPECT_LT(c.loop.constraint_residual(), 1e-12);
  pcdgen::Vec<Coin::n> qdot;
  const double theta = c.q(3), rho = c.P.p_rho;
  qdot << -0.3 * std::sin(theta), 0.3 * std::cos(theta), 0.0, 0.0;  // 0.3 m/s sideways, no rolling
  const unsigned status = c.loop.update(1e-3, c.q, qdot, c.u);
  EXPECT_EQ(status & pcdgen::control_refused, 0u);
  EXPECT_NE(status & pcdgen::control_residual, 0u);
  // As ṡ = [ẋ − ρ cos θ φ̇, ẏ − ρ sin θ φ̇] = the sideways velocity, norm 0.3; the scale is
  // max(1, ‖As‖_F ‖ṡ‖) = max(1, sqrt(2 + ρ²)·0.3).
  const double scale = std::max(1.0, std::sqrt(2.0 + rho * rho) * 0.3);
  EXPECT_NEAR(c.loop.constraint_residual(), 0.3 / scale, 1e-12);
}

// The pose-only update differentiates successive poses: its v is that of the backward difference,
// computed here on its own.
TEST(ControlLoop, ThePoseOnlyUpdateDifferentiatesThePoses) {
  CoinLoop c;
  pcdgen::Vec<Coin::n> q1 = c.q;
  const double theta = c.q(3), rho = c.P.p_rho, h = 1e-3;
  q1 += h * (pcdgen::Vec<Coin::n>() << rho * std::cos(theta), rho * std::sin(theta), 1.0, 0.5).finished();
  pcdgen::ControlLoop<Coin> loop;
  loop.configure({});
  ASSERT_EQ(loop.activate(0.0, c.q, c.qdot), pcdgen::control_ok);
  pcdgen::Vec<Coin::ni> u;
  ASSERT_EQ(loop.update(h, q1, u) & pcdgen::control_refused, 0u);
  const pcdgen::Vec<Coin::n> difference = (q1 - c.q) / h;
  Coin::Kinematics k;
  const pcdgen::Vec<Coin::nv> v = pcdgen::shape_velocity<Coin>(c.P, q1, difference, k);
  EXPECT_LT((loop.velocity() - v).norm(), 1e-12 * (1 + v.norm())) << loop.velocity().transpose();
  EXPECT_NEAR(loop.velocity()(1), 0.5, 1e-9);  // ṙ = θ̇
  // A pose-only update at the same time as the last one is refused as going backwards.
  EXPECT_EQ(loop.update(h, q1, u), pcdgen::control_time_backwards);
  // A refused pose (a NaN, a jump past max_gap) leaves the filter alone: the next good pose is
  // differentiated against q1.
  pcdgen::Vec<Coin::n> bad = q1;
  bad(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(loop.update(2 * h, bad, u), pcdgen::control_non_finite_input);
  EXPECT_EQ(loop.update(100 * h, q1 + pcdgen::Vec<Coin::n>::Constant(1.0), u), pcdgen::control_time_jump);
  const pcdgen::Vec<Coin::n> q2 = q1 + h * difference;
  ASSERT_EQ(loop.update(2 * h, q2, u) & pcdgen::control_refused, 0u);
  const pcdgen::Vec<Coin::nv> v2 = pcdgen::shape_velocity<Coin>(c.P, q2, difference, k);
  EXPECT_LT((loop.velocity() - v2).norm(), 1e-9 * (1 + v2.norm())) << loop.velocity().transpose();
}

}  // namespace
