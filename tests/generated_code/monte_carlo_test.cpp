// exam_: the Monte Carlo study's pieces (runtime/pcdgen/monte_carlo.hpp): percentiles of a known
// sample, initial states inside their box and different per run, and success judged in each
// quantity's own unit (a run that stops with a small position error but a heading error above the
// angle fails; metres and radians are never added).
#include <gtest/gtest.h>

#include <limits>

#include <pcdgen/monte_carlo.hpp>

#include "wmr_formation4/wmr_formation4.hpp"

namespace {

using Formation = pcdgen_sys_wmr_formation4::Model;

TEST(MonteCarlo, DistributionIsMedianNinetiethPercentileAndWorst) {
  std::vector<double> v;
  for (int i = 10; i >= 1; --i) v.push_back(i);  // 1 … 10, unsorted
  const pcdgen::Distribution d = pcdgen::distribution(v);
  EXPECT_DOUBLE_EQ(d.median, 5.5);
  EXPECT_DOUBLE_EQ(d.p90, 9.0);  // nearest rank: the 9th of 10
  EXPECT_DOUBLE_EQ(d.worst, 10.0);
  EXPECT_EQ(pcdgen::distribution({}).median, -1.0);
}

// A value a run could not establish (NaN) is left out of the statistics and counted.
TEST(MonteCarlo, DistributionLeavesOutValuesThatAreNotFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const pcdgen::Distribution d = pcdgen::distribution({3, nan, 1, 2, nan});
  EXPECT_EQ(d.not_finite, 2);
  EXPECT_DOUBLE_EQ(d.median, 2.0);
  EXPECT_DOUBLE_EQ(d.worst, 3.0);
  const pcdgen::Distribution none = pcdgen::distribution({nan});
  EXPECT_EQ(none.not_finite, 1);
  EXPECT_EQ(none.median, -1.0);
}

TEST(MonteCarlo, InitialStatesStayInTheirBoxAndDifferPerRun) {
  const Formation::Params P;
  Formation::Gains G;
  pcdgen::Vec<Formation::n> q0, dq0;
  Formation::initial_state(P, G, q0, dq0);
  pcdgen::MonteCarloSettings mc;
  mc.box_s = 0.1, mc.box_r = 0.2;
  const auto a = pcdgen::draw_initial_configuration<Formation>(q0, mc, 1);
  const auto b = pcdgen::draw_initial_configuration<Formation>(q0, mc, 2);
  EXPECT_GT((a - b).norm(), 0.0);
  for (int i = 0; i < Formation::n; ++i)
    EXPECT_LE(std::abs(a(i) - q0(i)), i < Formation::ns ? mc.box_s : mc.box_r) << i;
  EXPECT_EQ(a, pcdgen::draw_initial_configuration<Formation>(q0, mc, 1));  // reproducible
}

TEST(MonteCarlo, SuccessNeedsTheStopAndBothTolerancesSeparately) {
  const Formation::Params P;
  Formation::Gains G;
  Formation::controller_gains(G, 0);
  pcdgen::Vec<Formation::n> q0, dq0;
  Formation::initial_state(P, G, q0, dq0);
  pcdgen::SimulationSettings s;
  s.t_final = Formation::default_t_final;
  s.dt = Formation::default_dt;
  s.pbsc = G.pbsc_thresholds;
  pcdgen::MonteCarloSettings mc;
  mc.position_tolerance = 1.0, mc.heading_tolerance = 1.0;  // loose: the run succeeds
  const pcdgen::MonteCarloRun loose = pcdgen::monte_carlo_run<Formation>(P, G, q0, s, mc, 3);
  ASSERT_TRUE(loose.stopped);
  EXPECT_TRUE(loose.success);
  EXPECT_GT(loose.error_r, 0.0);
  mc.heading_tolerance = 0.5 * loose.error_r;  // the same run, with a heading bound it misses
  EXPECT_FALSE(pcdgen::monte_carlo_run<Formation>(P, G, q0, s, mc, 3).success);
  mc.heading_tolerance = 1.0, mc.position_tolerance = 0.5 * loose.error_s;  // now the distance
  EXPECT_FALSE(pcdgen::monte_carlo_run<Formation>(P, G, q0, s, mc, 3).success);
  s.t_final = 0.5;  // does not stop: no success, however small the errors may look
  mc.position_tolerance = mc.heading_tolerance = 1e9;
  EXPECT_FALSE(pcdgen::monte_carlo_run<Formation>(P, G, q0, s, mc, 3).success);
}

}  // namespace
