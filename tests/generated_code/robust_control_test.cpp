// The controllers of Sec. IV-D on the committed generated systems:
//   - the generated ∂Qsr/∂θ is the exact change of Qsr ṙ with the uncertain parameters (compared
//     with the generated dynamic terms at two parameter sets, not with the regressor's own code);
//   - along adaptive-PBVC runs with parameter error, V's = Vs + ½ θ̃ᵀΓ⁻¹θ̃ never increases beyond
//     integration error, while the plain PBVC's Vs does (the test can fail);
//   - the robust PBSC's η bounds σ̄(Q̃sr) for every θ in the bounds (SVD in the test), and its
//     sliding term removes the energy leak while r moves, up to a sampling error that vanishes with h;
//   - with exact parameters and the specs' actuator limits both converge; the hopping robot, whose
//     constraint holds its inertias, is refused with the generator's reason.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <pcdgen/simulation.hpp>
#include <pcdgen/simulator_options.hpp>

#include "hopping_robot/hopping_robot.hpp"
#include "vertical_coin/vertical_coin.hpp"
#include "wmr_formation4/wmr_formation4.hpp"

namespace {

using pcdgen::Controller;
using Formation = pcdgen_sys_wmr_formation4::Model;
template <int R>
using Vec = pcdgen::Vec<R>;

template <class Model>
typename Model::Params parameters_at(typename Model::Params P, const pcdgen::ThetaVec<Model>& theta) {
  for (int k = 0; k < Model::uncertain_count; ++k) Model::parameter(P, Model::uncertain_parameters[k]) = theta(k);
  return P;
}

template <class Model>
pcdgen::ThetaVec<Model> random_theta(std::mt19937& rng) {
  pcdgen::ThetaVec<Model> theta;
  for (int k = 0; k < Model::uncertain_count; ++k)
    theta(k) = std::uniform_real_distribution<double>(Model::uncertain_lower[k], Model::uncertain_upper[k])(rng);
  return theta;
}

template <class Model>
pcdgen::State<Model> random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  pcdgen::State<Model> x;
  for (int i = 0; i < Model::n; ++i) x.q(i) = 2.0 * unit(rng);
  for (int i = 0; i < Model::nv; ++i) x.v(i) = unit(rng);
  return x;
}

// Qsr(P) ṙ from the generated dynamic terms.
template <class Model>
Vec<Model::nu> qsr_times_rdot(const typename Model::Params& P, const pcdgen::State<Model>& x) {
  auto w = std::make_unique<pcdgen::Workspace<Model>>();
  pcdgen::evaluate_terms<Model>(P, x.q, x.v, *w);
  Vec<Model::nu> out;
  pcdgen::pattern_times(w->terms.Qsr, Vec<Model::nr>(x.v.template tail<Model::nr>()), out);
  return out;
}

// fn(x, θ, regressor at P and x) at `trials` random states and parameter sets in the bounds.
template <class Model, class Fn>
void at_random_samples(unsigned seed, int trials, const typename Model::Params& P, Fn fn) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    const pcdgen::State<Model> x = random_state<Model>(rng);
    const pcdgen::ThetaVec<Model> theta = random_theta<Model>(rng);
    pcdgen::Regressor<Model> reg;
    pcdgen::evaluate_regressor<Model>(P, x.q, x.v, reg);
    fn(x, theta, reg);
  }
}

TEST(Uncertainty, GeneratedStructureOfTheSpecs) {
  EXPECT_TRUE(Formation::uncertainty_available);
  EXPECT_EQ(Formation::uncertain_count, 8);  // m and Ic of each of the four robots
  EXPECT_TRUE(pcdgen_sys_vertical_coin::Model::uncertainty_available);
  // The hopping robot's constraint is its angular momentum, Ib θ̇b + ml l² θ̇l = 0: Ds holds the
  // inertias, so Sec. IV-D's premise (a kinematic reduction) fails, and the generator says so.
  EXPECT_FALSE(pcdgen_sys_hopping_robot::Model::uncertainty_available);
  EXPECT_NE(std::string(pcdgen_sys_hopping_robot::Model::uncertainty_note).find("'Ib'"), std::string::npos);
}

TEST(Uncertainty, RegressorIsTheExactChangeOfQsrRdot) {
  using Model = Formation;
  const typename Model::Params P{};
  const pcdgen::ThetaVec<Model> theta0 = pcdgen::uncertain_values<Model>(P);
  double worst = 0;
  at_random_samples<Model>(11, 50, P, [&](const auto& x, const auto& theta, const auto& reg) {
    const Vec<Model::nu> exact = qsr_times_rdot<Model>(parameters_at<Model>(P, theta), x) - qsr_times_rdot<Model>(P, x);
    const Vec<Model::nu> affine = reg.Y * (theta - theta0);
    worst = std::max(worst, (exact - affine).norm() / std::max(1.0, exact.norm()));
    EXPECT_GT(exact.norm(), 1e-6);  // the check is not vacuous: Qsr ṙ does change with θ
  });
  EXPECT_LT(worst, 1e-12);
}

TEST(Uncertainty, SlidingGainBoundsTheLargestSingularValueOfTheQsrError) {
  using Model = Formation;
  const typename Model::Params P{};
  const pcdgen::ThetaVec<Model> theta0 = pcdgen::uncertain_values<Model>(P);
  double tightest = 0;
  at_random_samples<Model>(12, 50, P, [&](const auto& x, const auto& theta, const auto& reg) {
    auto w_true = std::make_unique<pcdgen::Workspace<Model>>(),
         w_nominal = std::make_unique<pcdgen::Workspace<Model>>();
    pcdgen::evaluate_terms<Model>(parameters_at<Model>(P, theta), x.q, x.v, *w_true);
    pcdgen::evaluate_terms<Model>(P, x.q, x.v, *w_nominal);
    const pcdgen::Mat<Model::nu, Model::nr> error = w_true->terms.Qsr.dense() - w_nominal->terms.Qsr.dense();
    const double sigma_max = Eigen::JacobiSVD<pcdgen::Mat<Model::nu, Model::nr>>(error).singularValues()(0);
    const double eta = pcdgen::sliding_gain_bound<Model>(reg, theta0);
    EXPECT_LE(sigma_max, eta * (1 + 1e-12));
    tightest = std::max(tightest, sigma_max / eta);
  });
  EXPECT_GT(tightest, 0.1);  // a bound, not an arbitrary large number
}

// Records Vs (the plant's, with its true Hs), the θ̂ each sample's us used, and max |ṙ|.
template <class Model>
struct LyapunovLog {
  std::vector<double>* V_s;
  std::vector<pcdgen::ThetaVec<Model>>* theta_hat;
  std::vector<double>* r_rate = nullptr;
  void header() const {}
  void row(const pcdgen::SampleRow<Model>& r) const {
    V_s->push_back(r.m.V_s);
    theta_hat->push_back(r.theta_hat);
    if (r_rate) r_rate->push_back(r.v.template tail<Model::nr>().template lpNorm<Eigen::Infinity>());
  }
};

struct LyapunovRun {
  double initial = 0, largest_increase = 0, final_value = 0;
  bool converged = false, at_bound = false, in_bounds = true;
};

// V's = Vs + ½ Σk θ̃k²/Γk along a run with ideal actuators (limits would break the argument's
// premise that the commanded us is applied), θ̃ = θ_plant − θ̂.
LyapunovRun lyapunov_run(Controller controller, double inertia_error, unsigned seed, double adaptation_gain = 1) {
  using Model = Formation;
  const typename Model::Params P{};
  typename Model::Gains G{};
  Model::controller_gains(G, pcdgen::gain_set(controller));
  // The formation's hand-chosen PBVC setting (ks = 5, ω = 3 rad/s, bs = kp = 5, kd = 2.45,
  // ϕs ≤ 0.02), at which the figures below were measured, not the spec's tuned one (its soft
  // heading loop, kp = 0.28, and ω = 1.8 rad/s turn the headings slowly, so Q̃sr ṙ leaks little
  // energy, and its stop set is tighter): these tests are about the adaptation, and need a run
  // whose leak is large and which stops within 12 s.
  G.g_ks = 5, G.g_w = 3, G.pbvc_stop.phi = 0.02;
  G.bs.fill(5), G.kp.fill(5), G.kd.fill(2.45);
  pcdgen::SimulationSettings s;
  s.controller = controller;
  s.t_final = 12;
  s.dt = 1e-3;
  s.actuators = false;
  s.realism.seed = seed;
  s.robustness.inertia_error = inertia_error;
  s.robustness.adaptation_gain = adaptation_gain;
  typename Model::Params plant = P;
  pcdgen::apply_inertia_error<Model>(plant, inertia_error, seed);
  const pcdgen::ThetaVec<Model> theta = pcdgen::uncertain_values<Model>(plant);
  pcdgen::Adaptation<Model> gains;
  gains.start(P, s.robustness.adaptation_gain);
  pcdgen::State<Model> x;
  Vec<Model::n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  x.v.setZero();
  std::vector<double> V_s;
  std::vector<pcdgen::ThetaVec<Model>> theta_hat;
  const pcdgen::SimulationSummary summary = pcdgen::simulate<Model>(P, G, x, s, LyapunovLog<Model>{&V_s, &theta_hat});
  LyapunovRun r;
  r.converged = summary.converged;
  for (const auto& th : theta_hat)
    for (int k = 0; k < Model::uncertain_count; ++k)
      r.at_bound = r.at_bound || th(k) == Model::uncertain_lower[k] || th(k) == Model::uncertain_upper[k],
      r.in_bounds = r.in_bounds && th(k) >= Model::uncertain_lower[k] && th(k) <= Model::uncertain_upper[k];
  std::vector<double> V(V_s.size());
  for (std::size_t k = 0; k < V.size(); ++k) {
    const pcdgen::ThetaVec<Model> e = theta - theta_hat[k];
    V[k] = V_s[k] + 0.5 * e.cwiseProduct(e).cwiseQuotient(gains.gamma).sum();
  }
  r.initial = V.front();
  r.final_value = V.back();
  for (std::size_t k = 1; k < V.size(); ++k) r.largest_increase = std::max(r.largest_increase, V[k] - V[k - 1]);
  return r;
}

TEST(AdaptivePbvc, LyapunovFunctionNeverIncreasesBeyondIntegrationError) {
  for (const double error : {0.3, 0.5})
    for (const unsigned seed : {1u, 2u, 3u}) {
      const LyapunovRun r = lyapunov_run(Controller::adaptive_pbvc, error, seed);
      SCOPED_TRACE("inertia error " + std::to_string(error) + ", seed " + std::to_string(seed));
      // Measured: no increase at all at dt = 1 ms (the plain PBVC's below rises by up to 1.8e-5).
      EXPECT_LT(r.largest_increase, 1e-7 * r.initial);
      EXPECT_LT(r.final_value, 0.5 * r.initial);  // and it does decrease
    }
}

TEST(AdaptivePbvc, ProjectionKeepsTheEstimateInItsBoundsAndTheLyapunovFunctionDecreasing) {
  // A thousand times the default gain drives θ̂ into its bounds; the projection holds it there.
  const LyapunovRun r = lyapunov_run(Controller::adaptive_pbvc, 0.5, 1, 1000);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.at_bound);
  EXPECT_TRUE(r.in_bounds);
  EXPECT_LT(r.largest_increase, 1e-7 * r.initial);
}

TEST(AdaptivePbvc, WithoutAdaptationTheEnergyLeaksThroughQsr) {
  // The same measure for the plain PBVC, whose θ̂ stays nominal: its Vs rises where Q̃sr ṙ feeds
  // energy in, far beyond the adaptive run's increments, so the test above can fail.
  double largest = 0;
  for (const unsigned seed : {1u, 2u, 3u}) {
    const LyapunovRun r = lyapunov_run(Controller::pbvc, 0.5, seed);
    largest = std::max(largest, r.largest_increase / r.initial);
  }
  EXPECT_GT(largest, 5e-6);  // measured 1.8e-5 of V's(0)
}

// PBSC's Vs along a run with ideal actuators: its largest sample-to-sample increase while r moves
// (max |ṙ| > εṙ, where the robust PBSC slides), relative to Vs(0).
double pbsc_leak_while_r_moves(Controller controller, double inertia_error, unsigned seed, double dt = 1e-3) {
  using Model = Formation;
  const typename Model::Params P{};
  typename Model::Gains G{};
  Model::controller_gains(G, pcdgen::gain_set(controller));
  pcdgen::SimulationSettings s;
  s.controller = controller;
  s.t_final = 15;
  s.dt = dt;
  s.actuators = false;
  s.pbsc = G.pbsc_thresholds;
  s.realism.seed = seed;
  s.robustness.inertia_error = inertia_error;
  pcdgen::State<Model> x;
  Vec<Model::n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  x.v.setZero();
  std::vector<double> V_s, rate;
  std::vector<pcdgen::ThetaVec<Model>> theta_hat;
  pcdgen::simulate<Model>(P, G, x, s, LyapunovLog<Model>{&V_s, &theta_hat, &rate});
  double largest = 0;
  for (std::size_t k = 1; k < V_s.size(); ++k)
    if (rate[k - 1] > s.pbsc.eps_dr) largest = std::max(largest, V_s[k] - V_s[k - 1]);
  return largest / V_s.front();
}

// Sampled with a zero-order hold, a sliding mode cannot make Vs decrease at every sample (νs
// crosses zero within a held sample), so "beyond integration error" is tested as a limit: the
// largest rate of increase, max ΔVs / h, vanishes as h → 0 for the robust PBSC, while the plain
// PBSC's leak through Q̃sr ṙ is a rate that stays. Measured (50 % error, three seeds): robust
// 2.9e-3 → 6.6e-4 of Vs(0) per second from h = 1 ms to 0.25 ms; plain 9.0e-3 at both.
TEST(RobustPbsc, SlidingTermAbsorbsTheEnergyLeakWhileRMoves) {
  auto leak_rate = [](Controller c, double dt) {
    double largest = 0;
    for (const unsigned seed : {1u, 2u, 3u}) largest = std::max(largest, pbsc_leak_while_r_moves(c, 0.5, seed, dt));
    return largest / dt;
  };
  const double robust_coarse = leak_rate(Controller::robust_pbsc, 1e-3);
  const double robust_fine = leak_rate(Controller::robust_pbsc, 2.5e-4);
  const double plain_coarse = leak_rate(Controller::pbsc, 1e-3);
  const double plain_fine = leak_rate(Controller::pbsc, 2.5e-4);
  EXPECT_LT(robust_fine, 0.4 * robust_coarse);  // vanishes with the step
  EXPECT_GT(plain_fine, 0.8 * plain_coarse);    // a physical leak: the same rate at any step
  EXPECT_LT(robust_fine, 0.15 * plain_fine);
}

template <class Model>
pcdgen::SimulationSummary run_with_spec_limits(Controller controller, double inertia_error = 0) {
  const typename Model::Params P{};
  typename Model::Gains G{};
  Model::controller_gains(G, pcdgen::gain_set(controller));
  pcdgen::SimulationSettings s;
  s.controller = controller;
  s.t_final = Model::default_t_final;
  s.dt = Model::default_dt;
  s.pbsc = G.pbsc_thresholds;
  s.robustness.inertia_error = inertia_error;
  pcdgen::State<Model> x;
  Vec<Model::n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  x.v.setZero();
  return pcdgen::simulate<Model>(P, G, x, s, pcdgen::CsvLogger<Model>(nullptr));
}

TEST(Sec4DControllers, ConvergeWithExactParametersWithinTheActuatorLimits) {
  for (const Controller c : {Controller::adaptive_pbvc, Controller::robust_pbsc}) {
    const pcdgen::SimulationSummary f = run_with_spec_limits<Formation>(c);
    EXPECT_TRUE(f.converged);
    EXPECT_LE(f.phi_s_final, f.stop_phi);
    const pcdgen::SimulationSummary coin = run_with_spec_limits<pcdgen_sys_vertical_coin::Model>(c);
    EXPECT_TRUE(coin.converged);
  }
}

TEST(Sec4DControllers, OnTheCoinQsrIsZeroSoTheyAreThePaperControllers) {
  // The coin's Qsr vanishes identically (its Ds is orthogonal to its rate of change under M): no
  // regressor, no sliding term, and the runs equal PBVC's and PBSC's exactly, even with an error.
  using Coin = pcdgen_sys_vertical_coin::Model;
  const auto a = run_with_spec_limits<Coin>(Controller::adaptive_pbvc, 0.3);
  const auto b = run_with_spec_limits<Coin>(Controller::pbvc, 0.3);
  EXPECT_EQ(a.t_stop, b.t_stop);
  EXPECT_EQ(a.error_final, b.error_final);
  const auto c = run_with_spec_limits<Coin>(Controller::robust_pbsc, 0.3);
  const auto d = run_with_spec_limits<Coin>(Controller::pbsc, 0.3);
  EXPECT_EQ(c.t_stop, d.t_stop);
  EXPECT_EQ(c.peak_sliding, 0.0);
}

TEST(Sec4DControllers, InertiaErrorMovesExactlyTheUncertainParameters) {
  using Model = Formation;
  typename Model::Params nominal{}, plant{};
  pcdgen::apply_inertia_error<Model>(plant, 0.2, 7);
  int up = 0;
  for (int i = 0; i < Model::parameter_count; ++i) {
    const bool uncertain = std::find(Model::uncertain_parameters.begin(), Model::uncertain_parameters.end(), i) !=
                           Model::uncertain_parameters.end();
    const double ratio = Model::parameter(plant, i) / Model::parameter(nominal, i);
    if (uncertain) {
      EXPECT_NEAR(std::abs(ratio - 1), 0.2, 1e-12);
      up += ratio > 1 ? 1 : 0;
    } else {
      EXPECT_EQ(ratio, 1.0);
    }
  }
  EXPECT_GT(up, 0);
  EXPECT_LT(up, Model::uncertain_count);  // signs drawn, not all one way (for this seed)
}

TEST(Sec4DControllers, RefusedWhereTheStructureIsMissing) {
  pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<pcdgen_sys_hopping_robot::Model>();
  const char* argv[] = {"simulate", "--controller", "adaptive-pbvc"};
  const std::string error = pcdgen::parse_simulator_command_for<pcdgen_sys_hopping_robot::Model>(3, argv, c);
  EXPECT_NE(error.find("Sec. IV-D"), std::string::npos) << error;
  EXPECT_NE(error.find("S depends on the uncertain parameter 'Ib'"), std::string::npos) << error;
  pcdgen::SimulatorCommand ok = pcdgen::default_simulator_command<Formation>();
  const char* fine[] = {"simulate", "--controller", "robust-pbsc", "--inertia-error", "0.3"};
  EXPECT_EQ(pcdgen::parse_simulator_command_for<Formation>(5, fine, ok), "");
  EXPECT_EQ(ok.settings.robustness.inertia_error, 0.3);
  const char* bad[] = {"simulate", "--inertia-error", "1.5"};
  EXPECT_NE(pcdgen::parse_simulator_command_for<Formation>(3, bad, ok), "");
}

}  // namespace
