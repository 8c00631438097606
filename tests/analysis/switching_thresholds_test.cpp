// exam_: Theorem 3's thresholds for the vertical coin against the closed form of Lemma 2 restated
// for its basis Ds = [ρ cos θ; ρ sin θ; 1]: DsᵀDs = ρ² + 1 and Hs = mρ² + J, so λ̄ = Hs/(ρ² + 1),
// c̄ = ρ² + 1 and εv* = 2 σ(bs)(D − 2δm)/(c̄ λ̄) = 2 bs (D − 2δm)/(mρ² + J).
#include <gtest/gtest.h>

#include "analysis/front_half.hpp"
#include "analysis/switching_thresholds.hpp"

namespace pcdgen {
namespace {

struct Coin {
  FrontHalf front = front_half(std::string(PCDGEN_SOURCE_DIR) + "/systems/vertical_coin.yaml");
  const Model& model = front.model;
  const Decomposition& d = front.decomposition;
  ControlTerms& terms = front.control;
};

TEST(SwitchingThresholds, CoinMatchesLemmaTwoInClosedForm) {
  Coin c;
  const double D = 0.026968, m = 2.0, J = 1.5, rho = 1.0, bs = 10.0;  // the spec's values
  c.terms.pbsc_thresholds.given.clear();
  const ThresholdDerivation t = switching_thresholds(c.model, c.d, c.terms, D, "test");
  ASSERT_TRUE(t.available) << t.reason;
  EXPECT_DOUBLE_EQ(t.value.delta_m, D / 4);
  EXPECT_DOUBLE_EQ(t.value.separation, D / 2);
  EXPECT_NEAR(t.basis_stretch, rho * rho + 1, 1e-12);
  EXPECT_NEAR(t.hs_gain, (m * rho * rho + J) / (rho * rho + 1), 1e-12);
  EXPECT_NEAR(t.value.eps_v_bound, 2 * bs * (D / 2) / (m * rho * rho + J), 1e-12);
  EXPECT_DOUBLE_EQ(t.value.eps_v, 0.9 * t.value.eps_v_bound);
  EXPECT_FALSE(t.eps_v_above_bound);
}

TEST(SwitchingThresholds, ASpecEpsVAboveTheBoundIsKeptButFlagged) {
  Coin c;
  c.terms.pbsc_thresholds.value.eps_v = 0.3, c.terms.pbsc_thresholds.given.insert("eps_v");
  const ThresholdDerivation t = switching_thresholds(c.model, c.d, c.terms, 0.026968, "test");
  EXPECT_DOUBLE_EQ(t.value.eps_v, 0.3);
  EXPECT_TRUE(t.eps_v_above_bound);
}

TEST(SwitchingThresholds, ASpecDeltaMTooWideForTheStripsFallsBackToAQuarterOfD) {
  Coin c;
  c.terms.pbsc_thresholds.value.delta_m = 0.5,
  c.terms.pbsc_thresholds.given.insert("delta_m");  // strips 2δm = 1 wide would overlap: D − 2δm < 0
  const ThresholdDerivation t = switching_thresholds(c.model, c.d, c.terms, 0.026968, "test");
  EXPECT_DOUBLE_EQ(t.value.delta_m, 0.026968 / 4);
  EXPECT_NE(t.delta_m_source.find("no gap"), std::string::npos) << t.delta_m_source;
  c.terms.pbsc_thresholds.value.delta_m = 0.005;  // narrow enough: the spec's value stands
  EXPECT_DOUBLE_EQ(switching_thresholds(c.model, c.d, c.terms, 0.026968, "test").value.delta_m, 0.005);
}

TEST(SwitchingThresholds, UnseparatedManifoldsGiveNoThresholds) {
  Coin c;
  EXPECT_FALSE(switching_thresholds(c.model, c.d, c.terms, 0.0, "test").available);
}

}  // namespace
}  // namespace pcdgen
