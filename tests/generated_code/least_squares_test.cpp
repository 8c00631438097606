// exam_: the runtime's minimum-norm least squares (runtime/pcdgen/least_squares.hpp, CGLS through
// products) against the pseudo-inverse solution of a dynamic-size complete orthogonal
// decomposition (independent of it), on over- and underdetermined, rank-deficient and
// inconsistent systems; and the supervisor's distances built on it against closed forms on the
// vertical coin, whose ϕs = ks/2 ‖s‖²: dist(s, G_σ) = ‖Π s‖ with Π the orthogonal projection on
// range Ds(r_σ) (G_σ = {s : Ds(r_σ)ᵀ s = 0}), and the potential error ‖s‖.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <random>

#include "pcdgen/least_squares.hpp"
#include "pcdgen/supervisors.hpp"
#include "vertical_coin/vertical_coin.hpp"

namespace {

using pcdgen::Mat;
using pcdgen::Vec;

// A = U diag(σ) Vᵀ with the given singular values (zeros allowed) and random orthogonal U, V.
template <int R, int C>
Mat<R, C> with_singular_values(const std::vector<double>& sigma, std::mt19937& rng) {
  std::normal_distribution<double> g;
  const Eigen::MatrixXd U = Eigen::MatrixXd::NullaryExpr(R, R, [&] { return g(rng); }).householderQr().householderQ();
  const Eigen::MatrixXd V = Eigen::MatrixXd::NullaryExpr(C, C, [&] { return g(rng); }).householderQr().householderQ();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(R, C);
  for (std::size_t i = 0; i < sigma.size(); ++i) S(static_cast<int>(i), static_cast<int>(i)) = sigma[i];
  return U * S * V.transpose();
}

template <int R, int C>
void expect_pseudo_inverse_solution(const Mat<R, C>& A, const Vec<R>& b, double tolerance) {
  const auto apply = [&](const Vec<C>& x, Vec<R>& y) { y = A * x; };
  const auto apply_transpose = [&](const Vec<R>& y, Vec<C>& x) { x = A.transpose() * y; };
  Vec<C> x;
  const pcdgen::LeastSquaresResult result = pcdgen::min_norm_least_squares<R, C>(apply, apply_transpose, b, x);
  const Eigen::MatrixXd Ad = A;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(Ad);
  cod.setThreshold(1e-10);
  const Eigen::VectorXd expected = cod.solve(Eigen::VectorXd(b));
  EXPECT_TRUE(result.converged) << result.iterations << " iterations";
  EXPECT_LE((Eigen::VectorXd(x) - expected).norm(), tolerance * (1 + expected.norm()));
}

TEST(MinNormLeastSquares, EqualsThePseudoInverseSolution) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  const auto random_vector = [&]<int R>() { return Vec<R>(Vec<R>::NullaryExpr([&] { return g(rng); })); };
  // Overdetermined, full column rank, inconsistent b: the least-squares solution.
  expect_pseudo_inverse_solution<8, 5>(with_singular_values<8, 5>({3, 2, 1, 0.5, 0.1}, rng),
                                       random_vector.operator()<8>(), 1e-9);
  // Underdetermined, full row rank: the minimum-norm solution of a consistent system.
  expect_pseudo_inverse_solution<4, 9>(with_singular_values<4, 9>({5, 1, 0.2, 0.05}, rng),
                                       random_vector.operator()<4>(), 1e-9);
  // Rank deficient (rank 3 of 6 × 6) and inconsistent: only the pseudo-inverse is unique.
  expect_pseudo_inverse_solution<6, 6>(with_singular_values<6, 6>({4, 2, 1, 0, 0, 0}, rng),
                                       random_vector.operator()<6>(), 1e-9);
  // Condition number 1e4.
  expect_pseudo_inverse_solution<7, 7>(with_singular_values<7, 7>({1, 0.5, 0.1, 0.01, 1e-3, 3e-4, 1e-4}, rng),
                                       random_vector.operator()<7>(), 1e-6);
}

TEST(MinNormLeastSquares, RightHandSideOrthogonalToTheRangeGivesZero) {
  Mat<3, 2> A;
  A << 1, 0, 0, 1, 0, 0;
  const Vec<3> b(0, 0, 2);
  Vec<2> x = Vec<2>::Constant(7);
  const auto result = pcdgen::min_norm_least_squares<3, 2>(
      [&](const Vec<2>& v, Vec<3>& y) { y = A * v; }, [&](const Vec<3>& y, Vec<2>& v) { v = A.transpose() * y; }, b, x);
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(result.iterations, 0);
  EXPECT_EQ(x.norm(), 0.0);
}

// An iteration limit too small for the system is reported, not hidden: the supervisor then
// treats the distance as not established.
TEST(MinNormLeastSquares, ReportsWhenItDidNotConverge) {
  std::mt19937 rng(5);
  const Mat<5, 5> A = with_singular_values<5, 5>({3, 2, 1, 0.5, 0.25}, rng);
  const Vec<5> b(1, -2, 0.5, 3, 1);
  Vec<5> x;
  const auto apply = [&](const Vec<5>& v, Vec<5>& y) { y = A * v; };
  const auto apply_transpose = [&](const Vec<5>& y, Vec<5>& v) { v = A.transpose() * y; };
  const auto limited = pcdgen::min_norm_least_squares<5, 5>(apply, apply_transpose, b, x, 1e-12, 2);
  EXPECT_FALSE(limited.converged);
  EXPECT_EQ(limited.iterations, 2);
  const auto full = pcdgen::min_norm_least_squares<5, 5>(apply, apply_transpose, b, x);
  EXPECT_TRUE(full.converged);
  EXPECT_LE(full.iterations, 2 * 5 + 10);
}

using Coin = pcdgen_sys_vertical_coin::Model;

TEST(SupervisorDistances, MatchTheClosedFormsOnTheCoin) {
  const Coin::Params P;
  const Coin::Gains G;
  pcdgen::DistanceScratch<Coin> scratch;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 20; ++trial) {
    Vec<Coin::n> q;
    for (int i = 0; i < Coin::n; ++i) q(i) = u(rng);
    Vec<Coin::nr> r_sigma;
    for (int i = 0; i < Coin::nr; ++i) r_sigma(i) = u(rng);
    Vec<Coin::n> q_sigma = q;
    q_sigma.tail<Coin::nr>() = r_sigma;
    Coin::Kinematics k;
    Coin::kinematics(P, q_sigma, k);
    const Eigen::MatrixXd Ds = k.Ds.dense();
    const Eigen::VectorXd s = q.head<Coin::ns>();
    const Eigen::VectorXd projected = Ds * (Ds.transpose() * Ds).ldlt().solve(Ds.transpose() * s);
    EXPECT_NEAR(pcdgen::manifold_distance<Coin>(P, G, q, r_sigma, scratch), projected.norm(), 1e-12) << trial;
    EXPECT_NEAR(pcdgen::potential_error<Coin>(P, G, q, scratch), s.norm(), 1e-12) << trial;
  }
}

}  // namespace
