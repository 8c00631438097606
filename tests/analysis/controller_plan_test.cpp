// The controller plan (analysis/controller_plan.hpp) on variants of systems/vertical_coin.yaml:
// which D Theorem 3's thresholds are derived from (the spec's pbsc.separation, else the source's,
// asked once, else none with the reason), against switching_thresholds called directly on the
// same terms; the PBSC's fallback settings without thresholds; and the uncertainty structure, the
// same as derive_uncertainty gives for the terms.
#include <gtest/gtest.h>

#include <string>
#include <type_traits>

#include "analysis/controller_plan.hpp"
#include "analysis/front_half.hpp"
#include "support/golden.hpp"

namespace pcdgen {
namespace {

// Only plan_controllers makes a plan, complete: there is no empty one to fill in afterwards.
static_assert(!std::is_default_constructible_v<ControllerPlan>);

const std::string kCoin = test::read_whole_file(std::string(PCDGEN_SOURCE_DIR) + "/systems/vertical_coin.yaml");

// The coin's spec with `from` (which must occur) replaced by `to`.
std::string coin_with(const std::string& from, const std::string& to) {
  std::string text = kCoin;
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The coin's switching line as systems/vertical_coin.yaml writes it (design's D-optimal set).
const std::string kSwitching = "switching: [{theta: -1.121689944}, {theta: 0.9727051589}, {theta: 3.067100261}]";

// A source that counts how often it is asked and answers D (or nothing when D ≤ 0).
struct CountingSource {
  double D;
  int* calls;
  SeparationEstimate operator()(const Model&, const Decomposition&, const ControlTerms&) const {
    ++*calls;
    SeparationEstimate e;
    if (D > 0) {
      e.found = true, e.D = D, e.source = "counting source";
    } else {
      e.reason = "the counting source has none";
    }
    return e;
  }
};

void expect_same_thresholds(const ThresholdDerivation& a, const ThresholdDerivation& b) {
  ASSERT_EQ(a.available, b.available);
  EXPECT_EQ(a.value.manifold_separation, b.value.manifold_separation);
  EXPECT_EQ(a.value.delta_m, b.value.delta_m);
  EXPECT_EQ(a.value.separation, b.value.separation);
  EXPECT_EQ(a.value.eps_v, b.value.eps_v);
  EXPECT_EQ(a.value.eps_v_bound, b.value.eps_v_bound);
  EXPECT_EQ(a.D_source, b.D_source);
}

TEST(ControllerPlan, TheSpecSeparationIsUsedAndTheSourceNeverAsked) {
  FrontHalf f = front_half_of_text(coin_with(kSwitching, kSwitching + "\n    separation: 0.04"), "coin.yaml");
  const ThresholdDerivation direct =
      switching_thresholds(f.model, f.decomposition, f.control, 0.04, "spec (control.pbsc.separation)");
  int calls = 0;
  const ControllerPlan plan = plan_controllers(f.model, f.decomposition, f.control, CountingSource{0.5, &calls});
  EXPECT_EQ(calls, 0);
  ASSERT_TRUE(plan.thresholds().available) << plan.thresholds().reason;
  EXPECT_EQ(plan.thresholds().value.manifold_separation, 0.04);
  expect_same_thresholds(plan.thresholds(), direct);
  // Available: the generated PBSC gets the derived values, D − 2δm included.
  EXPECT_EQ(plan.generated_thresholds().separation, 0.04 - 2 * plan.thresholds().value.delta_m);
}

TEST(ControllerPlan, WithoutASpecSeparationTheSourceIsAskedOnce) {
  FrontHalf f = front_half_of_text(kCoin, "coin.yaml");
  ASSERT_FALSE(f.control.pbsc_thresholds.has("separation"));
  const ThresholdDerivation direct = switching_thresholds(f.model, f.decomposition, f.control, 0.03, "counting source");
  int calls = 0;
  const ControllerPlan plan = plan_controllers(f.model, f.decomposition, f.control, CountingSource{0.03, &calls});
  EXPECT_EQ(calls, 1);
  expect_same_thresholds(plan.thresholds(), direct);

  calls = 0;
  const ControllerPlan none = plan_controllers(f.model, f.decomposition, f.control, CountingSource{0, &calls});
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(none.thresholds().available);
  EXPECT_NE(none.thresholds().reason.find("the counting source has none"), std::string::npos)
      << none.thresholds().reason;
  EXPECT_FALSE(plan_controllers(f.model, f.decomposition, f.control, no_separation).thresholds().available);
}

TEST(ControllerPlan, OneSwitchingConfigurationHasNoThresholdsAndTheSpecSettingsWithoutD) {
  FrontHalf f = front_half_of_text(coin_with(kSwitching, "switching: [{theta: 0}]\n    separation: 0.04"), "coin.yaml");
  int calls = 0;
  const ControllerPlan plan = plan_controllers(f.model, f.decomposition, f.control, CountingSource{0.5, &calls});
  EXPECT_EQ(calls, 0);
  EXPECT_FALSE(plan.thresholds().available);
  EXPECT_NE(plan.thresholds().reason.find("no switching set"), std::string::npos) << plan.thresholds().reason;
  // The spec's practice settings stand (eps_r: 0.1, delta_m as tuned); D, D − 2δm and εv* are
  // unknown (0) although the spec gives a D, since there is nothing it separates.
  const SwitchingThresholds g = plan.generated_thresholds();
  EXPECT_EQ(g.eps_r, 0.1);
  EXPECT_EQ(g.delta_m, f.control.pbsc_thresholds.value.delta_m);
  EXPECT_EQ(g.manifold_separation, 0.0);
  EXPECT_EQ(g.separation, 0.0);
  EXPECT_EQ(g.eps_v_bound, 0.0);
}

TEST(ControllerPlan, TheUncertaintyIsDerivedFromThePlansTerms) {
  FrontHalf f = front_half_of_text(kCoin, "coin.yaml");  // m, J and Ih marked uncertain
  const UncertaintyStructure direct = derive_uncertainty(f.model, f.decomposition, f.control);
  const ControllerPlan plan = plan_controllers(f.model, f.decomposition, f.control, no_separation);
  ASSERT_EQ(direct.parameters.size(), 3u);
  EXPECT_EQ(plan.uncertainty().parameters, direct.parameters);
  EXPECT_EQ(plan.uncertainty().verdict, direct.verdict);
  EXPECT_EQ(plan.uncertainty().reason, direct.reason);
  ASSERT_EQ(plan.uncertainty().dQsr.size(), direct.dQsr.size());
  for (std::size_t k = 0; k < direct.dQsr.size(); ++k)
    EXPECT_TRUE(plan.uncertainty().dQsr[k].sub(direct.dQsr[k]).is_zero_matrix());
}

}  // namespace
}  // namespace pcdgen
