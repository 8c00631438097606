// The cancellation baseline of eq. (32) (Sec. IV-D) on the committed generated
// systems. With exact parameters, the allocated input applied to the plant's reduced dynamics gives
// v̇ = w, the commanded accelerations, which this test computes from their formula (docs/design.md)
// and not with the runtime's function; with the masses 30 % off it does not, which is what
// cancellation's dependence on the parameters means. And a closed loop of the coin converges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <string_view>

#include <pcdgen/monte_carlo.hpp>
#include <pcdgen/simulation.hpp>

#include "hopping_robot/hopping_robot.hpp"
#include "vertical_coin/vertical_coin.hpp"
#include "wmr_formation4/wmr_formation4.hpp"

namespace {

using pcdgen::Controller;
template <int R>
using Vec = pcdgen::Vec<R>;

// A state near the spec's initial one, drawn per seed: q0 ± 0.3 per coordinate, v in ±0.5, t in [0, 3].
template <class Model>
struct RandomState {
  pcdgen::State<Model> x;
  double t = 0;
};

template <class Model>
RandomState<Model> random_state(const typename Model::Params& P, const typename Model::Gains& G, unsigned seed) {
  std::mt19937 rng(seed * 7919u + 5u);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RandomState<Model> s;
  Vec<Model::n> dq0;
  Model::initial_state(P, G, s.x.q, dq0);
  for (int i = 0; i < Model::n; ++i) s.x.q(i) += 0.3 * unit(rng);
  for (int i = 0; i < Model::nv; ++i) s.x.v(i) = 0.5 * unit(rng);
  s.t = 1.5 * (1.0 + unit(rng));
  return s;
}

// w from its formula: w_s = −bs νs − Dsᵀ(∂ϕs/∂s)ᵀ, w_r = r̈o − kd(ṙ − ṙo) − kp(r − ro), with the
// PBVC supervisor's reference at (t, q) (a copy of the one control_step uses, in the same state),
// angles wrapped into (−π, π]. Dense products: the systems here are small.
template <class Model>
Vec<Model::nv> commanded_accelerations(const typename Model::Params& P, const typename Model::Gains& G,
                                       const RandomState<Model>& s, pcdgen::PbvcSupervisor<Model> supervisor,
                                       const Vec<Model::n>& target, const pcdgen::Measures& m) {
  const Vec<Model::n>& q = s.x.q;
  const Vec<Model::nv>& v = s.x.v;
  Vec<Model::nr> ro, dro, ddro;
  supervisor.reference(P, G, s.t, q, m, target.template tail<Model::nr>(), ro, dro, ddro);
  typename Model::Kinematics k;
  Model::kinematics(P, q, k);
  Vec<Model::ns> grad;
  Model::phi_s_gradient(P, G, q, grad);
  const Eigen::MatrixXd Ds = k.Ds.dense();
  Vec<Model::nv> w;
  const Eigen::VectorXd Dst_grad = Ds.transpose() * grad;
  for (int i = 0; i < Model::nu; ++i) w(i) = -G.bs[i] * v(i) - Dst_grad(i);
  for (int i = 0; i < Model::nr; ++i) {
    double e = q(Model::ns + i) - ro(i);
    if (Model::r_is_angle[i]) e = std::remainder(e, 2 * std::numbers::pi);
    const double rdot = v(Model::nu + i);
    w(Model::nu + i) = ddro(i) - G.kd[i] * (rdot - dro(i)) - G.kp[i] * e;
  }
  return w;
}

// The controller's nominal parameters with every mass (a parameter whose spec name starts with
// 'm': m, ml, m1, ...) scaled by `factor`.
template <class Model>
typename Model::Params with_masses_scaled(typename Model::Params P, double factor) {
  int scaled = 0;
  for (int i = 0; i < Model::parameter_count; ++i)
    if (std::string_view(Model::parameter_names[i]).starts_with("m")) Model::parameter(P, i) *= factor, ++scaled;
  EXPECT_GT(scaled, 0) << Model::name << " has no mass parameter";
  return P;
}

struct Deviation {
  double error = 0, scale = 0;  // ‖v̇ − w‖ and max(1, ‖w‖)
};

// One control step of the baseline at a random state (controller: nominal P), then v̇ of the
// plant with parameters `plant` under the allocated input.
template <class Model>
Deviation deviation(const typename Model::Params& plant, unsigned seed) {
  const typename Model::Params P;
  typename Model::Gains G;
  Model::controller_gains(G, pcdgen::gain_set(Controller::cancellation));
  const RandomState<Model> s = random_state<Model>(P, G, seed);
  const auto w = std::make_unique<pcdgen::Workspace<Model>>();
  const auto plant_w = std::make_unique<pcdgen::Workspace<Model>>();
  const auto cs = std::make_unique<pcdgen::ControllerState<Model>>();
  Model::targets(P, G, cs->target_pbvc, cs->target_pbsc);
  const pcdgen::PbvcSupervisor<Model> supervisor = cs->pbvc;  // before the step changes it
  pcdgen::SampleRow<Model> row;
  const unsigned status = pcdgen::control_step<Model>(P, G, Controller::cancellation, s.t, s.x, *w, *cs, row);
  EXPECT_EQ(status, pcdgen::status_ok) << Model::name << " seed " << seed << ": " << pcdgen::status_text(status);
  const Vec<Model::nv> acc = commanded_accelerations<Model>(P, G, s, supervisor, cs->target_pbvc, row.m);
  Vec<Model::n> dq;
  Vec<Model::nv> dv;
  const unsigned plant_status = pcdgen::reduced_dynamics<Model>(plant, s.x.q, s.x.v, row.c.u, dq, dv, *plant_w);
  EXPECT_EQ(plant_status, pcdgen::status_ok) << Model::name << " seed " << seed;
  return {(dv - acc).norm(), std::max(1.0, acc.norm())};
}

constexpr unsigned states = 50;

template <class Model>
void expect_exact_cancellation() {
  const typename Model::Params P;
  for (unsigned seed = 1; seed <= states; ++seed) {
    const Deviation d = deviation<Model>(P, seed);
    EXPECT_LE(d.error, 1e-9 * d.scale) << Model::name << " seed " << seed;
  }
}

template <class Model>
void expect_parameter_dependence() {
  const typename Model::Params plant = with_masses_scaled<Model>(typename Model::Params{}, 1.3);
  for (unsigned seed = 1; seed <= states; ++seed) {
    const Deviation d = deviation<Model>(plant, seed);
    EXPECT_GT(d.error, 1e-3) << Model::name << " seed " << seed;
  }
}

TEST(Cancellation, ExactParametersGiveCommandedAccelerationsCoin) {
  expect_exact_cancellation<pcdgen_sys_vertical_coin::Model>();
}
TEST(Cancellation, ExactParametersGiveCommandedAccelerationsHopping) {
  expect_exact_cancellation<pcdgen_sys_hopping_robot::Model>();
}
TEST(Cancellation, ExactParametersGiveCommandedAccelerationsFormation) {
  expect_exact_cancellation<pcdgen_sys_wmr_formation4::Model>();
}

TEST(Cancellation, MassErrorBreaksCancellationCoin) { expect_parameter_dependence<pcdgen_sys_vertical_coin::Model>(); }
TEST(Cancellation, MassErrorBreaksCancellationHopping) {
  expect_parameter_dependence<pcdgen_sys_hopping_robot::Model>();
}
TEST(Cancellation, MassErrorBreaksCancellationFormation) {
  expect_parameter_dependence<pcdgen_sys_wmr_formation4::Model>();
}

// The closed loop of the coin with exact parameters and the spec's actuators: the PBVC stopping
// criterion fires and the run ends below the spec's stop thresholds.
TEST(Cancellation, CoinClosedLoopConverges) {
  using Model = pcdgen_sys_vertical_coin::Model;
  const typename Model::Params P;
  typename Model::Gains G;
  Model::controller_gains(G, pcdgen::gain_set(Controller::cancellation));
  pcdgen::SimulationSettings s;
  s.controller = Controller::cancellation;
  s.t_final = 20;
  s.dt = Model::default_dt;
  pcdgen::State<Model> x;
  Vec<Model::n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  x.v.setZero();
  const pcdgen::CsvLogger<Model> no_log(nullptr);
  const pcdgen::SimulationSummary summary = pcdgen::simulate<Model>(P, G, x, s, no_log);
  EXPECT_TRUE(summary.converged) << pcdgen::status_text(summary.status);
  EXPECT_GE(summary.t_stop, 0);
  EXPECT_EQ(summary.status, pcdgen::status_ok);
  EXPECT_LE(summary.phi_s_final, G.pbvc_stop.phi);
  EXPECT_LE(summary.kappa_s_final, G.pbvc_stop.kappa);
  EXPECT_NEAR(summary.t_end, s.t_final, 1e-9);
  std::printf("coin cancellation: t_stop = %.3f s, phi_s = %.3g, kappa_s = %.3g, error = %.3g, %d samples\n",
              summary.t_stop, summary.phi_s_final, summary.kappa_s_final, summary.error_final, summary.samples);
}

// The Monte Carlo runs the baseline too: runs from the default box around q0, with a 30 % plant
// parameter spread (the comparison of Sec. IV-D), stop under PBVC's rule.
TEST(Cancellation, CoinMonteCarloRunsStop) {
  using Model = pcdgen_sys_vertical_coin::Model;
  const typename Model::Params P;
  typename Model::Gains G;
  Model::controller_gains(G, pcdgen::gain_set(Controller::cancellation));
  pcdgen::SimulationSettings s;
  s.controller = Controller::cancellation;
  s.t_final = 15;
  s.dt = Model::default_dt;
  s.realism.enabled = true;
  s.realism.parameter_spread = 0.3;
  Vec<Model::n> q0, dq0;
  Model::initial_state(P, G, q0, dq0);
  const pcdgen::MonteCarloSettings mc;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const pcdgen::MonteCarloRun r = pcdgen::monte_carlo_run<Model>(P, G, q0, s, mc, seed);
    EXPECT_TRUE(r.stopped) << "seed " << seed;
    EXPECT_GT(r.t_stop, 0) << "seed " << seed;
  }
}

}  // namespace
