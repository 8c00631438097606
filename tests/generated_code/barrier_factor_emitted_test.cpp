// The emitted ∇ϕs and ∂²ϕs/∂s² of a barrier factor (analysis/barrier_factor.hpp: the product rule,
// unexpanded, with ϕ₀, F and each β_b computed once) against central differences of the emitted
// ϕs, which is ϕ₀·F written as it is: the coin with two posts (generated/) and the 3-robot
// formation with three pair barriers (generated at build time from systems/obstacles/).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "vertical_coin_obstacles/vertical_coin_obstacles.hpp"
#include "wmr_experiment3_separation/wmr_experiment3_separation.hpp"

namespace {

// `points` draws of q in [−lo, hi]ⁿ accepted by `free`; ∇ϕs to a central difference of ϕs with
// step 1e-6 and ∂²ϕs/∂si∂sj to the second difference with step 1e-4, relative to the scale of
// the largest entry at the point.
template <class Model, class Free>
void check_against_differences(double lo, double hi, const Free& free, int points) {
  const typename Model::Params P;
  const typename Model::Gains G;
  std::mt19937 draw(11);
  std::uniform_real_distribution<double> coordinate(lo, hi);
  int checked = 0;
  for (int attempt = 0; checked < points && attempt < 1000 * points; ++attempt) {
    pcdgen::Vec<Model::n> q;
    for (int i = 0; i < Model::n; ++i) q(i) = coordinate(draw);
    if (!free(q)) continue;
    ++checked;
    pcdgen::Vec<Model::ns> grad, grad_only;
    typename Model::PotentialHessian hess;
    Model::phi_s_derivatives(P, G, q, grad, hess);
    Model::phi_s_gradient(P, G, q, grad_only);
    const auto phi = [&](int i, double di, int j, double dj) {
      pcdgen::Vec<Model::n> x = q;
      x(i) += di;
      x(j) += dj;
      return Model::phi_s(P, G, x);
    };
    const pcdgen::Mat<Model::ns, Model::ns> H = hess.dense();
    const double scale = 1 + std::max(grad.cwiseAbs().maxCoeff(), H.cwiseAbs().maxCoeff());
    for (int i = 0; i < Model::ns; ++i) {
      const double h = 1e-6;
      const double central = (phi(i, h, i, 0) - phi(i, -h, i, 0)) / (2 * h);
      EXPECT_NEAR(grad(i), central, 1e-6 * scale) << "∂ϕs/∂s" << i << " at draw " << checked;
      EXPECT_NEAR(grad_only(i), grad(i), 1e-12 * scale);
      for (int j = 0; j < Model::ns; ++j) {
        const double k = 1e-4;
        const double second = (phi(i, k, j, k) - phi(i, k, j, -k) - phi(i, -k, j, k) + phi(i, -k, j, -k)) / (4 * k * k);
        EXPECT_NEAR(H(i, j), second, 1e-5 * scale) << "∂²ϕs/∂s" << i << "∂s" << j << " at draw " << checked;
      }
    }
  }
  EXPECT_EQ(checked, points);
}

TEST(BarrierFactorEmitted, CoinWithTwoPosts) {
  // systems/vertical_coin_obstacles.yaml: discs (1.35, −0.85) r 0.2 and (0.55, −0.25) r 0.1, the
  // contact point kept 0.3 m away; draws at least 0.1 m outside the inflated discs.
  const auto free = [](const pcdgen::Vec<4>& q) {
    return std::hypot(q(0) - 1.35, q(1) + 0.85) > 0.6 && std::hypot(q(0) - 0.55, q(1) + 0.25) > 0.5;
  };
  check_against_differences<pcdgen_sys_vertical_coin_obstacles::Model>(-1.5, 3.0, free, 20);
}

TEST(BarrierFactorEmitted, ThreeRobotSeparation) {
  // systems/obstacles/wmr_experiment3_separation.yaml: separation 0.3 m; draws 0.1 m beyond it.
  const auto free = [](const pcdgen::Vec<9>& q) {
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        if (std::hypot(q(2 * a) - q(2 * b), q(2 * a + 1) - q(2 * b + 1)) < 0.4) return false;
    return true;
  };
  check_against_differences<pcdgen_sys_wmr_experiment3_separation::Model>(-1.5, 1.5, free, 20);
}

}  // namespace
