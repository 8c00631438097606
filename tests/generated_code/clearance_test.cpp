// The runtime's clearance geometry (runtime/pcdgen/clearance.hpp) against closed-form distances,
// and the Monte Carlo's clear starts (runtime/pcdgen/monte_carlo.hpp): a start inside an obstacle
// is drawn again from the same stream, a box with no clear point gives up, and without obstacles
// the draw is the one it always was.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include <pcdgen/clearance.hpp>
#include <pcdgen/monte_carlo.hpp>

#include "vertical_coin/vertical_coin.hpp"

namespace {

using Coin = pcdgen_sys_vertical_coin::Model;

constexpr std::array<int, 2> kOneRobot[] = {{0, 1}};
constexpr std::array<double, 2> kSquareCcw[] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
constexpr std::array<double, 2> kSquareCw[] = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};

TEST(Clearance, DiscIsTheCentreDistanceLessBothRadii) {
  const pcdgen::ClearanceDisc disc{0, 0, 1};
  const pcdgen::ClearanceGeometry g{kOneRobot, 1, &disc, 1, nullptr, 0, 0.5, 0};
  const double s[] = {3, 4};
  EXPECT_DOUBLE_EQ(pcdgen::disc_clearance(g, 0, s), 5 - 1 - 0.5);
  const double inside[] = {0.3, 0.4};
  EXPECT_DOUBLE_EQ(pcdgen::least_clearance(g, inside), 0.5 - 1 - 0.5);
}

TEST(Clearance, ConvexPolygonInEitherOrientation) {
  for (const auto* vertices : {kSquareCcw, kSquareCw}) {
    const pcdgen::ClearancePolygon square{vertices, 4};
    EXPECT_DOUBLE_EQ(pcdgen::polygon_distance(square, 2, 0.5), 1.0);           // beside an edge
    EXPECT_DOUBLE_EQ(pcdgen::polygon_distance(square, 2, 2), std::sqrt(2.0));  // off a corner
    EXPECT_DOUBLE_EQ(pcdgen::polygon_distance(square, 0.5, 0.25), -0.25);      // inside: the depth
    EXPECT_DOUBLE_EQ(pcdgen::polygon_distance(square, 1, 0.5), 0.0);           // on the boundary
  }
}

TEST(Clearance, PairsAreTheLeastCentreDistanceLessTheSeparation) {
  constexpr std::array<int, 2> three[] = {{0, 1}, {2, 3}, {4, 5}};
  const pcdgen::ClearanceGeometry g{three, 3, nullptr, 0, nullptr, 0, 0.1, 0.3};
  const double s[] = {0, 0, 3, 4, 0, 1};
  ASSERT_EQ(g.count(), 1);
  double out[1];
  pcdgen::clearances(g, s, out);
  EXPECT_DOUBLE_EQ(out[0], 1 - 0.3);
}

// A run that diverged is never clear: a NaN or infinite coordinate gives NaN, which compares false
// with everything (std::hypot(∞, NaN) is ∞, and std::min would drop a NaN).
TEST(Clearance, ANonFiniteConfigurationIsNotClear) {
  const pcdgen::ClearanceDisc disc{0, 0, 1};
  const pcdgen::ClearancePolygon square{kSquareCcw, 4};
  const pcdgen::ClearanceGeometry g{kOneRobot, 1, &disc, 1, &square, 1, 0, 0};
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const double bad : {nan, inf, -inf}) {
    const double s[] = {5, bad};
    EXPECT_TRUE(std::isnan(pcdgen::least_clearance(g, s))) << bad;
    EXPECT_FALSE(pcdgen::least_clearance(g, s) > 0) << bad;
  }
  EXPECT_TRUE(std::isnan(pcdgen::least_of(1.0, nan)));
  EXPECT_TRUE(std::isnan(pcdgen::least_of(nan, 1.0)));
}

pcdgen::Vec<Coin::n> coin_start() {
  const Coin::Params P;
  Coin::Gains G;
  pcdgen::Vec<Coin::n> q0, dq0;
  Coin::initial_state(P, G, q0, dq0);
  return q0;
}

TEST(MonteCarloClearance, WithoutObstaclesTheDrawIsUnchanged) {
  const auto q0 = coin_start();
  pcdgen::MonteCarloSettings mc;
  mc.box_s = 1;
  int draws = -1;
  const auto a = pcdgen::draw_initial_configuration<Coin>(q0, mc, 3, &draws);
  EXPECT_EQ(draws, 1);
  EXPECT_EQ(a, pcdgen::draw_initial_configuration<Coin>(q0, mc, 3));
}

// A disc over most of the box around q0: every accepted start is outside it (checked here with the
// closed form), and some seeds needed more than one draw.
TEST(MonteCarloClearance, AStartInAnObstacleIsDrawnAgain) {
  const auto q0 = coin_start();
  const pcdgen::ClearanceDisc disc{q0(0), q0(1), 0.8};
  const pcdgen::ClearanceGeometry g{kOneRobot, 1, &disc, 1, nullptr, 0, 0.1, 0};
  pcdgen::MonteCarloSettings mc;
  mc.box_s = 1;
  mc.obstacles = &g;
  int redrawn = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    int draws = -1;
    const auto q = pcdgen::draw_initial_configuration<Coin>(q0, mc, seed, &draws);
    ASSERT_GE(draws, 1) << seed;
    EXPECT_GT(std::hypot(q(0) - q0(0), q(1) - q0(1)), 0.8 + 0.1) << seed;
    for (int i = 0; i < Coin::n; ++i) EXPECT_LE(std::abs(q(i) - q0(i)), i < Coin::ns ? mc.box_s : mc.box_r);
    redrawn += draws > 1;
  }
  // The inflated disc covers π·0.9²/4 ≈ 64 % of the 2 × 2 box: 20 seeds without a redraw would
  // have probability 0.36²⁰.
  EXPECT_GT(redrawn, 0);
}

TEST(MonteCarloClearance, ABoxWithNoClearStartGivesUp) {
  const auto q0 = coin_start();
  const pcdgen::ClearanceDisc disc{q0(0), q0(1), 10};
  const pcdgen::ClearanceGeometry g{kOneRobot, 1, &disc, 1, nullptr, 0, 0, 0};
  pcdgen::MonteCarloSettings mc;
  mc.obstacles = &g;
  mc.runs = 1;
  int draws = -1;
  pcdgen::draw_initial_configuration<Coin>(q0, mc, 1, &draws);
  EXPECT_EQ(draws, 0);
  const Coin::Params P;
  Coin::Gains G;
  Coin::controller_gains(G, 0);
  pcdgen::SimulationSettings s;
  s.t_final = 1;
  const pcdgen::MonteCarloRun r = pcdgen::monte_carlo_run<Coin>(P, G, q0, s, mc, 1);
  EXPECT_EQ(r.start_draws, 0);
  EXPECT_FALSE(r.success);
  EXPECT_LT(r.clearance_least, 0);
}

}  // namespace
