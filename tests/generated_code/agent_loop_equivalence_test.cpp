// The same multi-agent system emitted with agent loops and unrolled (generate --unrolled-agents):
// every generated function gives the same values at random states, and so does a closed loop.
// The system (tests/generated_code/specs/agent_loop/coins3.yaml, three coins whose masses differ)
// is not in the paper; the unrolled copy is the same spec under another system name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "coins3/coins3.hpp"
#include "coins3_unrolled/coins3_unrolled.hpp"
#include "pcdgen/simulation.hpp"

namespace {

using Loop = pcdgen_sys_coins3::Model;
using Unrolled = pcdgen_sys_coins3_unrolled::Model;
static_assert(Loop::n == Unrolled::n && Loop::nv == Unrolled::nv && Loop::ni == Unrolled::ni);
static_assert(Loop::angles == Unrolled::angles, "the same angles give the stage bodies their sin and cos");

double worst = 0;  // the largest relative difference seen, for the report

template <class A, class B>
void expect_same(const A& a, const B& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (int i = 0; i < static_cast<int>(a.size()); ++i) {
    const double x = a.data()[i], y = b.data()[i];
    const double error = std::abs(x - y) / (1 + std::abs(x));
    worst = std::max(worst, error);
    EXPECT_LE(error, 1e-13) << what << " entry " << i << ": " << x << " against " << y;
  }
}

template <class A, class B>
void expect_same_pattern(const A& a, const B& b, const char* what) {
  expect_same(Eigen::Map<const Eigen::VectorXd>(a.values.data(), static_cast<Eigen::Index>(a.values.size())),
              Eigen::Map<const Eigen::VectorXd>(b.values.data(), static_cast<Eigen::Index>(b.values.size())), what);
}

std::string read(const char* path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(AgentLoopEquivalence, TheLoopHeaderHasLoopsAndTheOtherNone) {
  // Otherwise the comparison below would compare a form with itself.
  EXPECT_NE(read(PCDGEN_LOOP_HEADER).find("for (int agent = 0; agent < 3; ++agent)"), std::string::npos);
  EXPECT_EQ(read(PCDGEN_UNROLLED_HEADER).find("for (int agent"), std::string::npos);
}

TEST(AgentLoopEquivalence, EveryFunctionAgreesAtRandomStates) {
  const Loop::Params P;
  const Unrolled::Params Pu;
  const Loop::Gains G;
  const Unrolled::Gains Gu;
  Loop::Params by_index = P;
  Unrolled::Params by_index_u = Pu;
  for (int i = 0; i < Loop::parameter_count; ++i)
    ASSERT_EQ(Loop::parameter(by_index, i), Unrolled::parameter(by_index_u, i));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-2.0, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    pcdgen::Vec<Loop::n> q, dq;
    pcdgen::Vec<Loop::nv> v, rhs;
    pcdgen::Vec<Loop::ni> u;
    for (int i = 0; i < Loop::n; ++i) q(i) = unit(rng), dq(i) = unit(rng);
    for (int i = 0; i < Loop::nv; ++i) v(i) = unit(rng), rhs(i) = unit(rng);
    for (int i = 0; i < Loop::ni; ++i) u(i) = unit(rng);

    pcdgen::Mat<Loop::n, Loop::n> M, Mu, C, Cu;
    Loop::inertia(P, q, M), Unrolled::inertia(Pu, q, Mu);
    expect_same(M, Mu, "M");
    Loop::coriolis(P, q, dq, C), Unrolled::coriolis(Pu, q, dq, Cu);
    expect_same(C, Cu, "C");

    Loop::Kinematics k;
    Unrolled::Kinematics ku;
    Loop::DynamicTerms d;
    Unrolled::DynamicTerms du;
    Loop::ActuationMatrix B;
    Unrolled::ActuationMatrix Bu;
    Loop::AllocationMatrix StB;
    Unrolled::AllocationMatrix StBu;
    pcdgen::Vec<Loop::n> q_dot, q_dot_u, tau0, tau0u, dV, dVu;
    pcdgen::Vec<Loop::nv> f0, f0u;
    Loop::AngleTrig trig;
    pcdgen::angle_trig<Loop>(q, trig);
    Loop::state_terms(P, trig, q, v, k, q_dot, d, B, tau0, dV, StB, f0);
    Unrolled::state_terms(Pu, trig, q, v, ku, q_dot_u, du, Bu, tau0u, dVu, StBu, f0u);
    expect_same_pattern(k.Ds, ku.Ds, "Ds");
    expect_same_pattern(k.beta, ku.beta, "beta");
    expect_same_pattern(k.S, ku.S, "S");
    expect_same(q_dot, q_dot_u, "S v");
    expect_same_pattern(d.Hs, du.Hs, "Hs");
    expect_same_pattern(d.Qs, du.Qs, "Qs");
    expect_same_pattern(d.Hr, du.Hr, "Hr");
    expect_same_pattern(d.Qr, du.Qr, "Qr");
    expect_same_pattern(d.Qsr, du.Qsr, "Qsr");
    expect_same_pattern(d.Qrs, du.Qrs, "Qrs");
    expect_same_pattern(B, Bu, "B");
    expect_same_pattern(StB, StBu, "StB");
    expect_same(tau0, tau0u, "tau0");
    expect_same(dV, dVu, "dV");
    expect_same(f0, f0u, "f0");

    Loop::kinematics(P, q, k), Unrolled::kinematics(Pu, q, ku);
    expect_same_pattern(k.S, ku.S, "kinematics S");
    Loop::dynamic_terms(P, q, dq, d), Unrolled::dynamic_terms(Pu, q, dq, du);
    expect_same_pattern(d.Qsr, du.Qsr, "dynamic_terms Qsr");
    Loop::actuation(P, q, B, tau0), Unrolled::actuation(Pu, q, Bu, tau0u);
    expect_same_pattern(B, Bu, "actuation B");
    Loop::ConstraintMatrix A_s;
    Unrolled::ConstraintMatrix A_su;
    Loop::constraint(P, q, A_s), Unrolled::constraint(Pu, q, A_su);
    expect_same_pattern(A_s, A_su, "As");

    pcdgen::Vec<Loop::n> dq1, dq2;
    pcdgen::Vec<Loop::nv> dv1, dv2;
    pcdgen::DiagonalDynamicsCheck c1, c2;
    Loop::ParameterTerms pt1;
    Unrolled::ParameterTerms pt2;
    Loop::parameter_terms(P, pt1, c1), Unrolled::parameter_terms(Pu, pt2, c2);
    expect_same(pt1.inverse_pivot, pt2.inverse_pivot, "parameter_terms 1/H_ii");
    EXPECT_EQ(c1.hs_smallest, c2.hs_smallest);
    EXPECT_EQ(c1.hr_largest, c2.hr_largest);
    Loop::diagonal_dynamics(P, pt1, trig, q, v, u, dq1, dv1, c1);
    Unrolled::diagonal_dynamics(Pu, pt2, trig, q, v, u, dq2, dv2, c2);
    expect_same(dq1, dq2, "diagonal_dynamics q̇");
    expect_same(dv1, dv2, "diagonal_dynamics v̇");
    EXPECT_EQ(c1.hs_smallest, c2.hs_smallest);
    EXPECT_EQ(c1.hr_largest, c2.hr_largest);
    const pcdgen::Vec<Loop::nu> us = rhs.head<Loop::nu>();
    const pcdgen::Vec<Loop::nr> ur = rhs.tail<Loop::nr>();
    Loop::diagonal_dynamics_projected(P, pt1, trig, q, v, us, ur, dq1, dv1, c1);
    Unrolled::diagonal_dynamics_projected(Pu, pt2, trig, q, v, us, ur, dq2, dv2, c2);
    expect_same(dv1, dv2, "diagonal_dynamics_projected v̇");

    if constexpr (Loop::allocation_by_blocks) {
      pcdgen::Vec<Loop::ni> a1, a2;
      pcdgen::Vec<Loop::allocation_blocks> det1, det2, bound1, bound2;
      Loop::allocation_solve(P, q, rhs, a1, det1, bound1);
      Unrolled::allocation_solve(Pu, q, rhs, a2, det2, bound2);
      expect_same(a1, a2, "allocation u");
      expect_same(det1, det2, "allocation det");
    }
    pcdgen::Vec<Loop::ns> g1, g2;
    Loop::phi_s_gradient(P, G, q, g1), Unrolled::phi_s_gradient(Pu, Gu, q, g2);
    expect_same(g1, g2, "grad phi_s");
  }
  std::printf("largest relative difference: %.3g\n", worst);
}

TEST(AgentLoopEquivalence, ClosedLoopRunsAgree) {
  for (const pcdgen::Controller controller : {pcdgen::Controller::pbvc, pcdgen::Controller::pbsc}) {
    const Loop::Params P;
    const Unrolled::Params Pu;
    const Loop::Gains G;
    const Unrolled::Gains Gu;
    pcdgen::SimulationSettings settings;
    settings.controller = controller;
    settings.t_final = 3.0;
    settings.pbsc = G.pbsc_thresholds;
    pcdgen::State<Loop> x;
    pcdgen::State<Unrolled> xu;
    for (int i = 0; i < Loop::n; ++i) x.q(i) = xu.q(i) = 0.3 * std::sin(1.0 + i);
    x.v.setZero();
    xu.v.setZero();
    const pcdgen::CsvLogger<Loop> no_log(nullptr);
    const pcdgen::CsvLogger<Unrolled> no_log_u(nullptr);
    const auto a = pcdgen::simulate<Loop>(P, G, x, settings, no_log);
    const auto b = pcdgen::simulate<Unrolled>(Pu, Gu, xu, settings, no_log_u);
    EXPECT_EQ(a.status, pcdgen::status_ok);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.samples, b.samples);
    EXPECT_GT(a.samples, 1000);
    EXPECT_NEAR(a.phi_s_final, b.phi_s_final, 1e-9 * (1 + a.phi_s_final));
    EXPECT_NEAR(a.kappa_s_final, b.kappa_s_final, 1e-9 * (1 + a.kappa_s_final));
    EXPECT_NEAR(a.error_final, b.error_final, 1e-9 * (1 + a.error_final));
    EXPECT_LT(a.phi_s_final, 0.99 * Loop::phi_s(P, G, x.q));  // the run did something
  }
}

}  // namespace
