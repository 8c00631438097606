// check_: the generated code of one system (PCDGEN_SYSTEM_HEADER / PCDGEN_SYSTEM_NAMESPACE),
// against an independent numeric solution of the constrained Lagrange–d'Alembert equations (2),
// and the closed-loop properties of Sec. IV. Compiled with -Wall -Wextra -Wpedantic -Werror.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <pcdgen/simulation.hpp>
#include <random>

#include PCDGEN_SYSTEM_HEADER

namespace {

using Model = PCDGEN_SYSTEM_NAMESPACE::Model;
constexpr int n = Model::n, ns = Model::ns, nr = Model::nr, nv = Model::nv, ni = Model::ni, p = Model::p;
using pcdgen::Mat;
using pcdgen::Vec;

// Fourth-order central difference of a matrix function f(q) along direction d: (d/dt) f(q + t d).
template <int R, int C, class F>
Mat<R, C> directional_derivative(F f, const Vec<n>& q, const Vec<n>& d) {
  const double h = 1e-3;
  auto at = [&](double t) {
    Mat<R, C> m;
    f(Vec<n>(q + t * d), m);
    return m;
  };
  return (at(-2 * h) - 8 * at(-h) + 8 * at(h) - at(2 * h)) / (12 * h);
}

struct RandomState {
  std::mt19937 rng{12345};
  std::uniform_real_distribution<double> unit{-1.0, 1.0};
  Model::Params P;
  Vec<n> q() {
    Vec<n> x;
    for (int i = 0; i < n; ++i) x(i) = i < ns ? unit(rng) : 1.0 + 0.5 * unit(rng);  // r in [0.5, 1.5]
    return x;
  }
  Vec<nv> v() {
    Vec<nv> x;
    for (int i = 0; i < nv; ++i) x(i) = unit(rng);
    return x;
  }
  Vec<ni> u() {
    Vec<ni> x;
    for (int i = 0; i < ni; ++i) x(i) = unit(rng);
    return x;
  }
};

// [M Aᵀ; A 0][q̈; λ] = [τ − C q̇; −Ȧ q̇], with C q̇ = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q from M alone (not the
// generated Christoffel C), and Ȧ by differentiating the generated constraint numerically.
Vec<n> kkt_acceleration(const Model::Params& P, const Vec<n>& q, const Vec<n>& dq, const Vec<n>& tau) {
  auto inertia = [&](const Vec<n>& x, Mat<n, n>& M) { Model::inertia(P, x, M); };
  Mat<n, n> M;
  Model::inertia(P, q, M);
  const Mat<n, n> Mdot = directional_derivative<n, n>(inertia, q, dq);
  Vec<n> grad;
  for (int k = 0; k < n; ++k) {
    Vec<n> e = Vec<n>::Zero();
    e(k) = 1;
    grad(k) = dq.dot(directional_derivative<n, n>(inertia, q, e) * dq);
  }
  const Vec<n> Cdq = Mdot * dq - 0.5 * grad;
  auto constraint = [&](const Vec<n>& x, Mat<p, n>& A) {
    Model::ConstraintMatrix As;
    Model::constraint(P, x, As);
    A.setZero();
    A.template leftCols<ns>() = As.dense();
  };
  Mat<p, n> A;
  constraint(q, A);
  const Mat<p, n> Adot = directional_derivative<p, n>(constraint, q, dq);
  Mat<n + p, n + p> K = Mat<n + p, n + p>::Zero();
  K.template topLeftCorner<n, n>() = M;
  K.template topRightCorner<n, p>() = A.transpose();
  K.template bottomLeftCorner<p, n>() = A;
  Vec<n + p> rhs;
  rhs.template head<n>() = tau - Cdq;
  rhs.template tail<p>() = -(Adot * dq);
  return Vec<n>(K.fullPivLu().solve(rhs).template head<n>());
}

TEST(GeneratedDynamics, AgreeWithTheConstrainedLagrangeDAlembertEquations) {
  RandomState rs;
  pcdgen::Workspace<Model> w;
  for (int trial = 0; trial < 20; ++trial) {
    const Vec<n> q = rs.q();
    const Vec<nv> v = rs.v();
    const Vec<ni> u = rs.u();
    Vec<n> dq;
    Vec<nv> dv;
    ASSERT_EQ(pcdgen::reduced_dynamics<Model>(rs.P, q, v, u, dq, dv, w), pcdgen::status_ok);
    Model::ActuationMatrix B;
    Vec<n> tau0, dV;
    Model::actuation(rs.P, q, B, tau0);
    Model::potential_gradient(rs.P, q, dV);
    const Vec<n> tau = B.dense() * u + tau0 - dV;  // B u + τ0 − ∂V/∂q, as applied
    auto kinematics = [&](const Vec<n>& x, Mat<n, nv>& S) {
      Model::Kinematics k;
      Model::kinematics(rs.P, x, k);
      S = k.S.dense();
    };
    Mat<n, nv> S;
    kinematics(q, S);
    const Vec<n> ddq_reduced = S * dv + directional_derivative<n, nv>(kinematics, q, dq) * v;
    const Vec<n> ddq_kkt = kkt_acceleration(rs.P, q, dq, tau);
    EXPECT_LT((ddq_reduced - ddq_kkt).norm(), 1e-9 * (1.0 + ddq_kkt.norm())) << "trial " << trial;
    // Driving (9)-(10) with the projected controls Sᵀτ (eq. 12) gives the same motion.
    Vec<n> dq2;
    Vec<nv> dv2;
    const Vec<nv> projected = S.transpose() * tau;
    ASSERT_EQ(pcdgen::reduced_dynamics_projected<Model>(rs.P, q, v, projected.head<Model::nu>(), projected.tail<nr>(),
                                                        dq2, dv2, w),
              pcdgen::status_ok);
    EXPECT_LT((dv2 - dv).norm(), 1e-12 * (1.0 + dv.norm()));
    // The velocity satisfies the constraint exactly: As ṡ = 0 (eq. 3).
    Model::ConstraintMatrix As;
    Model::constraint(rs.P, q, As);
    EXPECT_LT((As.dense() * dq.head<ns>()).norm(), 1e-12 * (1.0 + dq.norm()));
  }
}

// The workspace keeps the parameter terms (1/H_ii of the pivots of P alone) of the last P: a run
// whose parameters change between evaluations (a perturbation study, the true plant beside the
// nominal controller) must get each P's dynamics, never the cached ones of another.
TEST(GeneratedDynamics, EachParameterChangeReachesTheDynamicsThroughOneWorkspace) {
  RandomState rs;
  pcdgen::Workspace<Model> shared;
  const Vec<n> q = rs.q();
  const Vec<nv> v = rs.v();
  const Vec<ni> u = rs.u();
  Vec<n> dq_nominal, dq;
  Vec<nv> dv_nominal, dv;
  ASSERT_EQ(pcdgen::reduced_dynamics<Model>(rs.P, q, v, u, dq_nominal, dv_nominal, shared), pcdgen::status_ok);
  for (int i = 0; i < Model::parameter_count; ++i) {
    Model::Params changed = rs.P;
    Model::parameter(changed, i) *= 1.25;
    ASSERT_EQ(pcdgen::reduced_dynamics<Model>(changed, q, v, u, dq, dv, shared), pcdgen::status_ok);
    pcdgen::Workspace<Model> fresh;
    Vec<n> dq_fresh;
    Vec<nv> dv_fresh;
    ASSERT_EQ(pcdgen::reduced_dynamics<Model>(changed, q, v, u, dq_fresh, dv_fresh, fresh), pcdgen::status_ok);
    EXPECT_EQ(dv, dv_fresh) << Model::parameter_names[i];
    EXPECT_EQ(dq, dq_fresh) << Model::parameter_names[i];
    // And back: the nominal parameters give the nominal dynamics again.
    ASSERT_EQ(pcdgen::reduced_dynamics<Model>(rs.P, q, v, u, dq, dv, shared), pcdgen::status_ok);
    EXPECT_EQ(dv, dv_nominal) << Model::parameter_names[i];
  }
}

// The simulator's first RK4 stage reads the terms the control step stored (evaluate_terms) instead
// of evaluating them again: it must give the dynamics of a full evaluation at that state.
TEST(GeneratedDynamics, TheFirstStageFromTheStoredTermsIsAFullEvaluation) {
  RandomState rs;
  pcdgen::Workspace<Model> stored, full;
  for (int trial = 0; trial < 10; ++trial) {
    const Vec<n> q = rs.q();
    const Vec<nv> v = rs.v();
    const Vec<ni> u = rs.u();
    pcdgen::evaluate_terms<Model>(rs.P, q, v, stored);
    Vec<n> dq1, dq2;
    Vec<nv> dv1, dv2;
    ASSERT_EQ(pcdgen::reduced_dynamics_evaluated<Model>(rs.P, v, u, dq1, dv1, stored), pcdgen::status_ok);
    ASSERT_EQ(pcdgen::reduced_dynamics<Model>(rs.P, q, v, u, dq2, dv2, full), pcdgen::status_ok);
    EXPECT_LT((dq1 - dq2).norm(), 1e-13 * (1.0 + dq2.norm())) << "trial " << trial;
    EXPECT_LT((dv1 - dv2).norm(), 1e-12 * (1.0 + dv2.norm())) << "trial " << trial;
  }
}

// An RK4 step rotates the angles' sin and cos from the step's state to each later stage
// (pcdgen/angles.hpp). It must be the step whose stages each compute their own: RK4 written out
// here over reduced_dynamics(), which evaluates sin and cos at the stage's angles. Steps long
// enough that some increments exceed pcdgen::rotation_limit take the other branch.
TEST(GeneratedDynamics, AnRk4StepWithRotatedAnglesIsOneWhoseStagesComputeTheirOwn) {
  RandomState rs;
  pcdgen::Workspace<Model> w, reference_w;
  const auto derivative = [&](const pcdgen::State<Model>& at, const Vec<ni>& u, Vec<n>& dq, Vec<nv>& dv) {
    return pcdgen::reduced_dynamics<Model>(rs.P, at.q, at.v, u, dq, dv, reference_w);
  };
  for (double h : {1e-3, 1e-2, 0.1, 0.5}) {
    for (int trial = 0; trial < 10; ++trial) {
      pcdgen::State<Model> x{rs.q(), rs.v()};
      const Vec<ni> u = rs.u();
      pcdgen::State<Model> y = x, k1, k2, k3, k4, at;
      ASSERT_EQ(derivative(x, u, k1.q, k1.v), pcdgen::status_ok);
      at = {x.q + 0.5 * h * k1.q, x.v + 0.5 * h * k1.v};
      ASSERT_EQ(derivative(at, u, k2.q, k2.v), pcdgen::status_ok);
      at = {x.q + 0.5 * h * k2.q, x.v + 0.5 * h * k2.v};
      ASSERT_EQ(derivative(at, u, k3.q, k3.v), pcdgen::status_ok);
      at = {x.q + h * k3.q, x.v + h * k3.v};
      ASSERT_EQ(derivative(at, u, k4.q, k4.v), pcdgen::status_ok);
      const Vec<n> q = x.q + (h / 6.0) * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q);
      const Vec<nv> v = x.v + (h / 6.0) * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
      ASSERT_EQ(pcdgen::rk4_step<Model>(rs.P, y, u, h, w), pcdgen::status_ok);
      EXPECT_LT((y.q - q).norm(), 1e-14 * (1.0 + q.norm())) << "h = " << h << ", trial " << trial;
      EXPECT_LT((y.v - v).norm(), 1e-13 * (1.0 + v.norm())) << "h = " << h << ", trial " << trial;
      // From the terms the control step stores (evaluate_terms), the angles' values among them.
      pcdgen::State<Model> z = x;
      pcdgen::evaluate_terms<Model>(rs.P, x.q, x.v, w);
      ASSERT_EQ(pcdgen::rk4_step<Model>(rs.P, z, u, h, w, /*evaluated=*/true), pcdgen::status_ok);
      EXPECT_LT((z.q - q).norm(), 1e-14 * (1.0 + q.norm())) << "h = " << h << ", trial " << trial;
      EXPECT_LT((z.v - v).norm(), 1e-12 * (1.0 + v.norm())) << "h = " << h << ", trial " << trial;
    }
  }
}

pcdgen::State<Model> initial_state(const Model::Params& P, const Model::Gains& G) {
  pcdgen::State<Model> x;
  Vec<n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  Model::Kinematics k;
  Model::kinematics(P, x.q, k);
  x.v = k.S.dense().colPivHouseholderQr().solve(dq0);
  return x;
}

// eq. (12): the inputs the runtime allocates reproduce the requested projected controls,
// Sᵀ(B u + τ0 − ∂V/∂q) = [us; ur], with SᵀB formed here from the generated S and B (not from the
// generated block inverses, nor the runtime's factorisation).
TEST(GeneratedDynamics, AllocationReproducesTheProjectedControls) {
  RandomState rs;
  for (int k = 0; k < 20; ++k) {
    const Vec<n> q = rs.q();
    pcdgen::Workspace<Model> w;
    pcdgen::evaluate_terms<Model>(rs.P, q, rs.v(), w);
    pcdgen::ControlOutput<Model> out;
    const Vec<nv> wanted = rs.v();
    out.us = wanted.template head<Model::nu>();
    out.ur = wanted.template tail<nr>();
    ASSERT_EQ(pcdgen::allocate<Model>(rs.P, q, w, out), pcdgen::status_ok) << "state " << k;
    Model::ActuationMatrix B;
    Vec<n> tau0, dV;
    Model::actuation(rs.P, q, B, tau0);
    Model::potential_gradient(rs.P, q, dV);
    const Vec<nv> got = w.kin.S.dense().transpose() * (B.dense() * out.u + tau0 - dV);
    EXPECT_LT((got - wanted).norm(), 1e-9 * (1 + wanted.norm())) << "state " << k;
  }
}

TEST(GeneratedDynamics, ConstraintHoldsOverA20SecondClosedLoopRun) {
  const Model::Params P;
  const Model::Gains G;
  pcdgen::SimulationSettings settings;
  settings.t_final = 20;
  settings.dt = 1e-3;
  const pcdgen::CsvLogger<Model> no_log(nullptr);
  const auto summary = pcdgen::simulate<Model>(P, G, initial_state(P, G), settings, no_log);
  EXPECT_EQ(summary.status, pcdgen::status_ok);
  EXPECT_LT(summary.max_constraint_residual, 1e-8);
}

// eq. (21): with us of eq. (19) and β = 0, Vs = κs + ϕs never increases, whatever r does.
void expect_passive(bool hold_r) {
  const Model::Params P;
  const Model::Gains G;
  pcdgen::State<Model> x = initial_state(P, G);
  x.v.tail<nr>().setZero();
  pcdgen::Workspace<Model> w;
  pcdgen::ControllerState<Model> cs;
  Model::targets(P, G, cs.target_pbvc, cs.target_pbsc);
  cs.pbsc.r_ref = x.q.tail<nr>();  // PD (25) to the current r: r stays where it is
  cs.pbsc.stopped = true;          // no switching
  pcdgen::SampleRow<Model> row;
  const double h = 2.5e-4;  // control at every step: the sampled loop approximates eq. (21) closely
  double previous = -1, first = -1, worst_increase = 0;
  for (int k = 0; k < 20000; ++k) {
    pcdgen::control_step<Model>(P, G, hold_r ? pcdgen::Controller::pbsc : pcdgen::Controller::pbvc, k * h, x, w, cs,
                                row);
    // r stays put up to the zero-order-hold error, first order in h (Qrs νs varies within a step;
    // without the decoupling term of eq. 25 r would move by O(1)).
    if (hold_r) {
      EXPECT_LT((x.q.tail<nr>() - cs.pbsc.r_ref).norm(), 0.5 * h);
    }
    const double Vs = row.m.V_s;
    if (first < 0) first = Vs;
    if (previous >= 0) worst_increase = std::max(worst_increase, Vs - previous);
    previous = Vs;
    pcdgen::rk4_step<Model>(P, x, row.c.u, h, w);
  }
  // Beyond integration error (RK4, inputs held over each step) Vs does not increase.
  EXPECT_LT(worst_increase, 1e-6 * std::max(1.0, first));
  EXPECT_LT(previous, first);
}

TEST(GeneratedDynamics, StorageFunctionNeverIncreasesWithRHeld) { expect_passive(true); }
TEST(GeneratedDynamics, StorageFunctionNeverIncreasesUnderPbvcExcitation) { expect_passive(false); }

}  // namespace
