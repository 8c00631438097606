// Simulation faults (runtime/pcdgen/simulation.hpp): a run that diverges, meets a NaN in its
// state or its input, or drifts off its constraint stops with the fault, its time and the state
// there, and its CSV holds finite rows only. The faults are forced on the committed vertical coin:
// absurd damping, and models derived from it whose input or constraint is made wrong on purpose.
// The expected times and states are read back from the run's own CSV, not from the runtime.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <pcdgen/simulation.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "vertical_coin/vertical_coin.hpp"

namespace {

using Coin = pcdgen_sys_vertical_coin::Model;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double infinity = std::numeric_limits<double>::infinity();

// The coin with a NaN in ∇ϕs (so in the input, not the state) once x < 0.5.
struct PoisonedInput : Coin {
  static void phi_s_gradient(const Params& P, const Gains& G, const pcdgen::Vec<n>& q, pcdgen::Vec<ns>& grad) noexcept {
    Coin::phi_s_gradient(P, G, q, grad);
    if (q(0) < 0.5) grad(0) = nan;
  }
};

// The coin whose kinematics turn NaN once x < 0.5: q̇ = S v, so the state of a step becomes
// non-finite (the step's stages reach x < 0.5 before a sample does). Both the kinematics and the
// fused evaluations the simulation uses (state_terms and diagonal_dynamics, which also return
// q̇ = S v) are poisoned.
struct PoisonedState : Coin {
  static_assert(Coin::diagonal_inertia, "the coin's RK4 stages run diagonal_dynamics, poisoned below");
  static void kinematics(const Params& P, const pcdgen::Vec<n>& q, Kinematics& k) noexcept {
    Coin::kinematics(P, q, k);
    if (q(0) < 0.5) k.S.values[decltype(k.S)::index(0, 0)] = nan;
  }
  static void state_terms(const Params& P, const AngleTrig& trig, const pcdgen::Vec<n>& q, const pcdgen::Vec<nv>& v,
                          Kinematics& k, pcdgen::Vec<n>& dq, DynamicTerms& d, ActuationMatrix& B, pcdgen::Vec<n>& tau0,
                          pcdgen::Vec<n>& dV, AllocationMatrix& StB, pcdgen::Vec<nv>& f0) noexcept {
    Coin::state_terms(P, trig, q, v, k, dq, d, B, tau0, dV, StB, f0);
    if (q(0) < 0.5) {
      k.S.values[decltype(k.S)::index(0, 0)] = nan;
      dq(0) = nan;
    }
  }
  static void diagonal_dynamics(const Params& P, const ParameterTerms& c, const AngleTrig& trig,
                                const pcdgen::Vec<n>& q, const pcdgen::Vec<nv>& v, const pcdgen::Vec<ni>& u,
                                pcdgen::Vec<n>& dq, pcdgen::Vec<nv>& dv,
                                pcdgen::DiagonalDynamicsCheck& check) noexcept {
    Coin::diagonal_dynamics(P, c, trig, q, v, u, dq, dv, check);
    if (q(0) < 0.5) {
      dq(0) = nan;
      check.dq(dq(0));
    }
  }
};

// The coin whose constraint, as the simulation measures it, is not the one its kinematics keep.
struct DriftingConstraint : Coin {
  static void constraint(const Params& P, const pcdgen::Vec<n>& q, ConstraintMatrix& A_s) noexcept {
    Coin::constraint(P, q, A_s);
    static_assert(ConstraintMatrix::index(1, 1) >= 0, "As(1, 1) is a nonzero of the coin");
    A_s.values[ConstraintMatrix::index(1, 1)] += 1e-3;
  }
};

struct Csv {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& name) const { return rows[row][column.at(name)]; }
};

struct Outcome {
  pcdgen::SimulationSummary summary;
  Csv csv;
  std::string text;
};

template <class Model>
Outcome run(const typename Model::Gains& G, pcdgen::SimulationSettings s) {
  const typename Model::Params P;
  pcdgen::State<Model> x;
  pcdgen::Vec<Model::n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  x.v.setZero();
  std::FILE* f = std::tmpfile();
  Outcome r;
  {
    const pcdgen::CsvLogger<Model> log(f);
    r.summary = pcdgen::simulate<Model>(P, G, x, s, log);
  }
  std::rewind(f);
  char buffer[4096];
  for (std::size_t got; (got = std::fread(buffer, 1, sizeof buffer, f)) > 0;) r.text.append(buffer, got);
  std::fclose(f);
  std::istringstream in(r.text);
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  for (std::size_t i = 0; std::getline(header, cell, ','); ++i) r.csv.column[cell] = i;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::vector<double> row;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    r.csv.rows.push_back(row);
  }
  return r;
}

pcdgen::SimulationSettings settings(double t_final) {
  pcdgen::SimulationSettings s;
  s.t_final = t_final;
  s.dt = Coin::default_dt;
  s.control_period = 0.01;
  Coin::Gains G;
  s.pbsc = G.pbsc_thresholds;
  s.actuators = false;  // ideal actuators: the spec's 20 N m limits would tame the absurd gains
  return s;
}

Coin::Gains gains() {
  Coin::Gains G;
  Coin::controller_gains(G, 0);
  return G;
}

// Every logged value is finite: the CSV never carries the fault itself.
void expect_finite_csv(const Outcome& r) {
  for (const char* word : {"nan", "inf"}) EXPECT_EQ(r.text.find(word), std::string::npos) << word;
  for (const auto& row : r.csv.rows)
    for (double v : row) ASSERT_TRUE(std::isfinite(v));
}

// The fault's state is the last logged row's: q, and v = [νs; ṙ].
void expect_state_of_last_row(const Outcome& r) {
  ASSERT_FALSE(r.csv.rows.empty());
  const std::size_t last = r.csv.rows.size() - 1;
  EXPECT_NEAR(r.csv.at(last, "t"), r.summary.fault_time, 1e-9);
  ASSERT_EQ(r.summary.fault_q.size(), std::size_t{Coin::n});
  ASSERT_EQ(r.summary.fault_v.size(), std::size_t{Coin::nv});
  for (int i = 0; i < Coin::n; ++i)
    EXPECT_NEAR(r.summary.fault_q[i], r.csv.at(last, Coin::coordinate_names[i]),
                1e-8 * (1 + std::abs(r.summary.fault_q[i])));
  EXPECT_NEAR(r.summary.fault_v[0], r.csv.at(last, "nu_s1"), 1e-8 * (1 + std::abs(r.summary.fault_v[0])));
  EXPECT_NEAR(r.summary.fault_v[1], r.csv.at(last, "dtheta"), 1e-8 * (1 + std::abs(r.summary.fault_v[1])));
}

// The coin's pivots J + m ρ² and Ih are of the parameters alone: they are inverted and tested once
// for each P (the generated parameter_terms()), not at each evaluation. A zero Ih must still be
// reported singular, with ṙ's acceleration zeroed, by the workspace that had the regular P before,
// and the regular P must be regular again after it.
TEST(SimulationFaults, AVanishingPivotOfTheParametersIsSingularThroughTheCachedTerms) {
  static_assert(Coin::uses_parameter_terms);
  Coin::Params P;
  pcdgen::Workspace<Coin> w;
  const pcdgen::Vec<Coin::n> q = pcdgen::Vec<Coin::n>::Constant(0.3);
  const pcdgen::Vec<Coin::nv> v = pcdgen::Vec<Coin::nv>::Constant(0.7);
  const pcdgen::Vec<Coin::ni> u = pcdgen::Vec<Coin::ni>::Constant(1.1);
  pcdgen::Vec<Coin::n> dq;
  pcdgen::Vec<Coin::nv> dv;
  ASSERT_EQ(pcdgen::reduced_dynamics<Coin>(P, q, v, u, dq, dv, w), pcdgen::status_ok);
  const pcdgen::Vec<Coin::nv> dv_regular = dv;
  Coin::Params singular = P;
  singular.p_Ih = 0;
  EXPECT_EQ(pcdgen::reduced_dynamics<Coin>(singular, q, v, u, dq, dv, w), pcdgen::status_singular_inertia);
  EXPECT_EQ(dv.tail<Coin::nr>(), pcdgen::Vec<Coin::nr>::Zero());
  pcdgen::State<Coin> x{q, v};
  EXPECT_EQ(pcdgen::rk4_step<Coin>(singular, x, u, 1e-3, w) & pcdgen::status_singular_inertia,
            pcdgen::status_singular_inertia);
  // The first stage from the stored terms (as after a control step) multiplies by the same
  // parameter terms, and reports the same.
  pcdgen::evaluate_terms<Coin>(singular, q, v, w);
  EXPECT_EQ(pcdgen::reduced_dynamics_evaluated<Coin>(singular, v, u, dq, dv, w), pcdgen::status_singular_inertia);
  EXPECT_EQ(dv.tail<Coin::nr>(), pcdgen::Vec<Coin::nr>::Zero());
  EXPECT_EQ(pcdgen::reduced_dynamics<Coin>(P, q, v, u, dq, dv, w), pcdgen::status_ok);
  EXPECT_EQ(dv, dv_regular);
}

TEST(SimulationFaults, OrdinaryRunsRaiseNone) {
  for (auto controller : {pcdgen::Controller::pbvc, pcdgen::Controller::pbsc}) {
    pcdgen::SimulationSettings s = settings(Coin::default_t_final);
    s.controller = controller;
    Coin::Gains G;
    Coin::controller_gains(G, controller == pcdgen::Controller::pbvc ? 0 : 1);
    const Outcome r = run<Coin>(G, s);
    EXPECT_EQ(r.summary.status, pcdgen::status_ok) << pcdgen::status_text(r.summary.status);
    EXPECT_EQ(r.summary.fault, pcdgen::status_ok);
    EXPECT_TRUE(r.summary.fault_q.empty());
    EXPECT_EQ(r.csv.rows.size(), static_cast<std::size_t>(r.summary.samples));
    EXPECT_LT(r.summary.max_constraint_residual, 1e-9);  // far below the drift tolerance
  }
}

TEST(SimulationFaults, AbsurdDampingDivergesAndIsReportedWithTimeAndState) {
  Coin::Gains G = gains();
  G.bs[0] = 1e200;
  const Outcome r = run<Coin>(G, settings(5));
  ASSERT_EQ(r.summary.fault, pcdgen::status_diverged) << pcdgen::status_text(r.summary.status);
  EXPECT_TRUE(r.summary.status & pcdgen::status_diverged);
  EXPECT_STREQ(pcdgen::status_text(r.summary.fault), "divergence (the state left the bound)");
  EXPECT_FALSE(r.summary.converged);
  EXPECT_GT(r.summary.fault_time, 0.0);
  EXPECT_EQ(r.summary.fault_limit, 1e6);
  EXPECT_GT(r.summary.fault_value, r.summary.fault_limit);
  expect_finite_csv(r);
  expect_state_of_last_row(r);
  // The state reported is the last within the bound (the step from it diverged); so is every row.
  for (double v : r.summary.fault_q) EXPECT_LE(std::abs(v), 1e6);
  for (double v : r.summary.fault_v) EXPECT_LE(std::abs(v), 1e6);
  for (std::size_t k = 0; k < r.csv.rows.size(); ++k)
    for (const char* c : {"x", "y", "phi", "theta", "nu_s1", "dtheta"}) EXPECT_LE(std::abs(r.csv.at(k, c)), 1e6);
  EXPECT_TRUE(std::isfinite(r.summary.phi_s_final) && std::isfinite(r.summary.error_final));
}

TEST(SimulationFaults, NonFiniteStateStopsOnTheLastFiniteOne) {
  const Outcome r = run<PoisonedState>(gains(), settings(Coin::default_t_final));
  ASSERT_EQ(r.summary.fault, pcdgen::status_non_finite) << pcdgen::status_text(r.summary.status);
  EXPECT_STREQ(pcdgen::status_text(r.summary.status), "non-finite value");
  EXPECT_GT(r.summary.fault_time, 0.0);
  expect_finite_csv(r);
  expect_state_of_last_row(r);  // the step from the last row's time failed
  EXPECT_GE(r.summary.fault_q[0], 0.5);
  EXPECT_TRUE(std::isfinite(r.summary.phi_s_final) && std::isfinite(r.summary.error_s_final));
}

TEST(SimulationFaults, OverflowingInputWithoutABoundIsNonFinite) {
  Coin::Gains G = gains();
  G.bs[0] = 1e200;
  pcdgen::SimulationSettings s = settings(5);
  s.divergence_bound = infinity;  // no divergence check: the input overflows at the next sample
  const Outcome r = run<Coin>(G, s);
  ASSERT_EQ(r.summary.fault, pcdgen::status_non_finite) << pcdgen::status_text(r.summary.status);
  expect_finite_csv(r);
  EXPECT_GT(r.summary.fault_time, 0.0);
  for (double v : r.summary.fault_q) EXPECT_TRUE(std::isfinite(v));
}

TEST(SimulationFaults, NonFiniteInputIsNotLogged) {
  const Outcome r = run<PoisonedInput>(gains(), settings(Coin::default_t_final));
  ASSERT_EQ(r.summary.fault, pcdgen::status_non_finite) << pcdgen::status_text(r.summary.status);
  expect_finite_csv(r);
  ASSERT_FALSE(r.csv.rows.empty());
  // The fault is at the first sample with x < 0.5; the CSV stops one sample before it.
  EXPECT_LT(r.summary.fault_q[0], 0.5);
  const std::size_t last = r.csv.rows.size() - 1;
  for (std::size_t k = 0; k <= last; ++k) EXPECT_GE(r.csv.at(k, "x"), 0.5);
  EXPECT_NEAR(r.summary.fault_time, r.csv.at(last, "t") + 0.01, 1e-9);
  EXPECT_EQ(r.summary.samples, static_cast<int>(r.csv.rows.size()));
}

TEST(SimulationFaults, ConstraintDriftBeyondTheToleranceStopsTheRun) {
  const Outcome r = run<DriftingConstraint>(gains(), settings(Coin::default_t_final));
  ASSERT_EQ(r.summary.fault, pcdgen::status_constraint_drift) << pcdgen::status_text(r.summary.status);
  EXPECT_STREQ(pcdgen::status_text(r.summary.status), "constraint drift (‖As ṡ‖ beyond the tolerance)");
  expect_finite_csv(r);
  expect_state_of_last_row(r);
  // The value is ‖As ṡ‖ of the drifting As at the fault's state, with ṡ from S(q) v.
  const Coin::Params P;
  pcdgen::Vec<Coin::n> q;
  pcdgen::Vec<Coin::nv> v;
  for (int i = 0; i < Coin::n; ++i) q(i) = r.summary.fault_q[i];
  for (int i = 0; i < Coin::nv; ++i) v(i) = r.summary.fault_v[i];
  Coin::Kinematics k;
  Coin::kinematics(P, q, k);
  const pcdgen::Vec<Coin::n> dq = k.S.dense() * v;
  Coin::ConstraintMatrix A;
  DriftingConstraint::constraint(P, q, A);
  const double residual = (A.dense() * dq.head<Coin::ns>()).norm();
  EXPECT_NEAR(r.summary.fault_value, residual, 1e-12 + 1e-9 * residual);
  EXPECT_GT(r.summary.fault_value, r.summary.fault_limit);
  EXPECT_NEAR(r.summary.fault_limit, 1e-6 * std::max(1.0, A.norm() * dq.head<Coin::ns>().norm()), 1e-15);
  EXPECT_GE(r.summary.max_constraint_residual, r.summary.fault_value);
}

}  // namespace
