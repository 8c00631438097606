// The barrier factor's product rule (analysis/barrier_factor.hpp) against ϕs differentiated
// directly by GiNaC, unexpanded, at random points of the free space: the coin with two posts, a
// polygon (log-sum-exp) and the 3-robot formation with its three pair barriers. The Hessian's
// structural pattern must hold every entry that is not zero there.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "analysis/barrier_factor.hpp"
#include "model/build_model.hpp"
#include "model/obstacles.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

double value_at(const ex& e, const GiNaC::exmap& at) {
  const ex v = e.subs(at).evalf();
  EXPECT_TRUE(GiNaC::is_a<GiNaC::numeric>(v)) << v;
  return GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double() : std::nan("");
}

// `points` draws of s: each robot's position uniform in the workspace, kept when every
// clearance is at least 0.05 m; the other coordinates of s uniform in [−1, 1].
void check_against_direct_derivatives(const std::string& spec, int points) {
  const Model model = build_model(read_spec_file(std::string(PCDGEN_SOURCE_DIR) + "/" + spec));
  ASSERT_TRUE(model.control.obstacles.has_value());
  const ObstacleSetup& o = *model.control.obstacles;
  const auto product = barrier_factor_derivatives(model);
  ASSERT_TRUE(product.has_value()) << spec << ": ϕs is not the product ϕ₀ · F";
  const unsigned ns = model.ns();
  std::vector<GiNaC::symbol> s;
  for (const auto& x : model.s) s.push_back(GiNaC::ex_to<GiNaC::symbol>(x.symbol));
  std::vector<ex> gradient(ns);
  std::vector<std::vector<ex>> hessian(ns, std::vector<ex>(ns));
  for (unsigned i = 0; i < ns; ++i) {
    gradient[i] = model.control.phi_s.diff(s[i]);
    for (unsigned j = 0; j < ns; ++j) hessian[i][j] = gradient[i].diff(s[j]);
  }
  std::vector<std::vector<bool>> stored(ns, std::vector<bool>(ns, false));
  for (const auto& [i, j] : product->hessian_pattern) stored[i][j] = true;

  std::mt19937 draw(7);
  std::uniform_real_distribution<double> unit(0, 1);
  int checked = 0;
  for (int attempt = 0; checked < points && attempt < 100 * points; ++attempt) {
    std::vector<double> q(ns);
    for (unsigned i = 0; i < ns; ++i) q[i] = 2 * unit(draw) - 1;
    for (const auto& p : o.position)
      for (int c = 0; c < 2; ++c)
        q[p[c]] = o.spec.workspace[c][0] + (o.spec.workspace[c][1] - o.spec.workspace[c][0]) * unit(draw);
    bool free = true;
    for (const double c : clearances(o, q.data())) free &= c > 0.05;
    GiNaC::exmap at = model.parameter_values();
    for (unsigned i = 0; i < ns; ++i) at[s[i]] = q[i];
    for (const auto& b : o.barriers) free &= value_at(b.beta, at) > 0.01;
    if (!free) continue;
    ++checked;
    const double phi = value_at(model.control.phi_s, at);
    const double scale = 1 + std::fabs(phi);
    for (unsigned i = 0; i < ns; ++i) {
      const double direct = value_at(gradient[i], at);
      EXPECT_NEAR(value_at(product->gradient(i, 0), at), direct, 1e-9 * (scale + std::fabs(direct)))
          << spec << ": ∂ϕs/∂" << s[i] << " at draw " << checked;
      for (unsigned j = 0; j < ns; ++j) {
        const double second = value_at(hessian[i][j], at);
        EXPECT_NEAR(value_at(product->hessian(i, j), at), second, 1e-9 * (scale + std::fabs(second)))
            << spec << ": ∂²ϕs/∂" << s[i] << "∂" << s[j] << " at draw " << checked;
        if (!stored[i][j]) {
          EXPECT_EQ(second, 0) << spec << ": entry (" << i << ", " << j << ") is outside the pattern but nonzero";
        }
      }
    }
  }
  EXPECT_EQ(checked, points) << spec << ": too few draws in the free space";
}

TEST(BarrierFactor, CoinWithTwoPostsMatchesTheDirectDerivatives) {
  check_against_direct_derivatives("systems/vertical_coin_obstacles.yaml", 20);
}

TEST(BarrierFactor, PolygonBarrierMatchesTheDirectDerivatives) {
  check_against_direct_derivatives("tests/report/specs/coin_obstacle_polygon.yaml", 20);
}

TEST(BarrierFactor, ThreeRobotSeparationMatchesTheDirectDerivatives) {
  check_against_direct_derivatives("systems/obstacles/wmr_experiment3_separation.yaml", 10);
}

// Without obstacles there is no factor: the generic derivation stays in charge.
TEST(BarrierFactor, AbsentWithoutObstacles) {
  const Model model = build_model(read_spec_file(std::string(PCDGEN_SOURCE_DIR) + "/systems/vertical_coin.yaml"));
  EXPECT_FALSE(barrier_factor_derivatives(model).has_value());
}

}  // namespace
}  // namespace pcdgen
