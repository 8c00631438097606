// The sparse pieces of pcdgen design against their dense definitions: the recorded
// structure of a SparseAssembly, the trace over a sparse factor, and Ipopt given a sparse
// Jacobian and Hessian reaching the same optimum as with dense ones.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <cmath>
#include <random>
#include <stdexcept>

#include "design/d_optimal.hpp"
#include "design/nlp.hpp"
#include "design/sparse_assembly.hpp"

namespace pcdgen {
namespace {

TEST(SparseAssembly, RecordsEachEntryOnceAndSumsRepeatedOnes) {
  SparseAssembly a;
  auto pass = [&](double* values, double scale) {
    a.begin(values);
    a.add(2, 1, 1 * scale);
    a.add(0, 0, 2 * scale);
    a.add(2, 1, 3 * scale);  // the same entry again: one slot, the values summed
    a.add(1, 3, 4 * scale);
    a.end();
  };
  pass(nullptr, 1);
  ASSERT_EQ(a.pattern().size(), 3u);
  EXPECT_EQ(a.pattern().rows, (std::vector<int>{2, 0, 1}));
  EXPECT_EQ(a.pattern().cols, (std::vector<int>{1, 0, 3}));
  std::vector<double> v(3, 99.0);  // stale values are cleared by begin
  pass(v.data(), 10);
  EXPECT_EQ(v, (std::vector<double>{40, 20, 40}));
}

TEST(SparseAssembly, RejectsAPassThatDiffersFromTheRecordedOne) {
  SparseAssembly a;
  a.begin(nullptr);
  a.add(0, 0, 1);
  a.add(1, 0, 1);
  a.end();
  std::vector<double> v(2);
  a.begin(v.data());
  a.add(0, 0, 1);
  EXPECT_THROW(a.add(0, 1, 1), std::logic_error);  // another entry than recorded
  a.begin(v.data());
  a.add(0, 0, 1);
  EXPECT_THROW(a.end(), std::logic_error);  // one entry short
}

TEST(DOptimal, TraceOverTheNonzerosOfASparseFactorIsTheDenseTrace) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  const int rows = 9, cols = 4;  // B is rows x cols (like ∂Ds/∂rⱼ), M is cols x rows
  Eigen::MatrixXd M(cols, rows);
  for (int i = 0; i < M.size(); ++i) M.data()[i] = normal(rng);
  std::vector<Eigen::Triplet<double>> t{{0, 1, 2.5}, {3, 1, -1.0}, {8, 3, 0.5}, {4, 0, 0.0}, {8, 3, 1.0}};
  Eigen::SparseMatrix<double> B(rows, cols);
  B.setFromTriplets(t.begin(), t.end());
  EXPECT_NEAR(trace_of_product(M, B), (M * Eigen::MatrixXd(B)).trace(), 1e-14);
  EXPECT_THROW(trace_of_product(M.transpose(), B), std::logic_error);
}

// min x0 + 2 x1 + x2 subject to x0² + x1² ≤ 1 and x1 + x2² = 1, x2 ≥ 0.5: the Jacobian has three
// of its six entries, the Hessian of the Lagrangian is diagonal. Dense and sparse must agree.
NonlinearProgram small_program(bool sparse) {
  NonlinearProgram p;
  p.x_lower = {-INFINITY, -INFINITY, 0.5};
  p.x_upper = {INFINITY, INFINITY, INFINITY};
  p.g_lower = {-INFINITY, 1};
  p.g_upper = {1, 1};
  p.objective = [](const double* x, double& f) { return f = x[0] + 2 * x[1] + x[2], true; };
  p.gradient = [](const double*, double* g) { return g[0] = 1, g[1] = 2, g[2] = 1, true; };
  p.constraints = [](const double* x, double* g) {
    g[0] = x[0] * x[0] + x[1] * x[1];
    g[1] = x[1] + x[2] * x[2];
    return true;
  };
  if (sparse) {
    p.jacobian_pattern = SparsePattern{{0, 0, 1, 1}, {0, 1, 1, 2}};
    p.hessian_pattern = SparsePattern{{0, 1, 2}, {0, 1, 2}};
    p.constraint_jacobian = [](const double* x, double* J) {
      J[0] = 2 * x[0], J[1] = 2 * x[1], J[2] = 1, J[3] = 2 * x[2];
      return true;
    };
    p.lagrangian_hessian = [](const double*, double, const double* l, double* H) {
      H[0] = 2 * l[0], H[1] = 2 * l[0], H[2] = 2 * l[1];
      return true;
    };
  } else {
    p.constraint_jacobian = [](const double* x, double* J) {
      J[0] = 2 * x[0], J[1] = 2 * x[1], J[2] = 0, J[3] = 0, J[4] = 1, J[5] = 2 * x[2];
      return true;
    };
    p.lagrangian_hessian = [](const double*, double, const double* l, double* H) {
      std::fill(H, H + 9, 0.0);
      H[0] = 2 * l[0], H[4] = 2 * l[0], H[8] = 2 * l[1];
      return true;
    };
  }
  return p;
}

TEST(Nlp, SparseJacobianAndHessianReachTheDenseOptimum) {
  const std::vector<double> start{0.1, 0.2, 1.0};
  const NlpResult dense = solve_nlp(small_program(false), start);
  const NlpResult sparse = solve_nlp(small_program(true), start);
  ASSERT_TRUE(dense.converged) << dense.status;
  ASSERT_TRUE(sparse.converged) << sparse.status;
  EXPECT_NEAR(sparse.objective, dense.objective, 1e-8);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sparse.x[i], dense.x[i], 1e-6);
}

TEST(Nlp, APatternAboveTheDiagonalOrOutOfRangeIsRefused) {
  NonlinearProgram p = small_program(true);
  p.hessian_pattern = SparsePattern{{0, 0, 2}, {0, 1, 2}};  // (0, 1) is in the upper triangle
  EXPECT_THROW(solve_nlp(p, {0.1, 0.2, 1.0}), std::logic_error);
  p = small_program(true);
  p.jacobian_pattern = SparsePattern{{0, 0, 1, 2}, {0, 1, 1, 2}};  // row 2: there are two constraints
  EXPECT_THROW(solve_nlp(p, {0.1, 0.2, 1.0}), std::logic_error);
}

}  // namespace
}  // namespace pcdgen
