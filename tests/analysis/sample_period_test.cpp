// The control period against the damping gains, on the vertical coin, whose inertias are
// constants of its parameters: Hr = Ih (the heading), and with the basis Ds = (ρ cos θ, ρ sin θ, 1)
// of rolling, Hs = m ρ² + J. The ratios kd·T/Ih and bs·T/(m ρ² + J) are written out here.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "analysis/front_half.hpp"
#include "analysis/sample_period.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

double parameter(const Model& model, const std::string& name) {
  for (const auto& p : model.parameters)
    if (p.name.name == name) return p.value;
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

TEST(SamplePeriod, RatiosAboveOneAreTheClosedFormsOfTheCoin) {
  // The coin with its hand-chosen gains (kd/Ih above bs/Hs, which the cases below need; the
  // committed spec's tuned gains have bs/Hs above kd/Ih).
  const FrontHalf f = front_half(std::string(PCDGEN_SOURCE_DIR) + "/tests/tune/specs/vertical_coin_hand_chosen.yaml");
  const Model& model = f.model;
  const double Ih = parameter(model, "Ih"), m = parameter(model, "m"), rho = parameter(model, "rho");
  const double J = parameter(model, "J");
  ASSERT_EQ(f.control.kd.size(), 1u);
  ASSERT_EQ(f.control.bs.size(), 1u);
  const double kd = f.control.kd[0], bs = f.control.bs[0];
  // The basis is the rolling one up to its sign: Hs is the constant m ρ² + J.
  ASSERT_EQ(f.decomposition.Hs.rows(), 1u);
  auto symbol = [&](const std::string& name) -> GiNaC::ex {
    for (const auto& p : model.parameters)
      if (p.name.name == name) return p.name.symbol;
    return 0;
  };
  const GiNaC::ex Hs_closed = symbol("m") * GiNaC::pow(symbol("rho"), 2) + symbol("J");
  ASSERT_TRUE(is_zero_exactly(f.decomposition.Hs(0, 0) - Hs_closed)) << f.decomposition.Hs(0, 0);
  const double Hs = m * rho * rho + J;

  // Halfway to the kd threshold: no warning (and bs is further below).
  const double T_kd = Ih / kd;  // kd·T/Ih = 1
  EXPECT_TRUE(sample_period_warnings(model, f.decomposition, f.control, 0.5 * T_kd).empty());
  // 1.2 × that period: kd's ratio is 1.2, bs's is below 1 as long as bs/Hs < kd/Ih.
  ASSERT_LT(bs / Hs, kd / Ih / 1.2);
  const auto one = sample_period_warnings(model, f.decomposition, f.control, 1.2 * T_kd);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].gain, "kd");
  EXPECT_EQ(one[0].entry, "Hr[theta,theta]");
  EXPECT_NEAR(one[0].ratio, 1.2, 1e-12);
  EXPECT_NEAR(one[0].rate_for_one, kd / Ih, 1e-9);
  EXPECT_NE(one[0].text().find("chatters"), std::string::npos) << one[0].text();
  // A period past bs's threshold twice over: both, kd's first (larger), kd's ratio ≥ 2 diverges.
  const double T = 2.5 * Hs / bs;
  const auto both = sample_period_warnings(model, f.decomposition, f.control, T);
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0].gain, "kd");
  EXPECT_NEAR(both[0].ratio, kd * T / Ih, 1e-9);
  EXPECT_EQ(both[1].gain, "bs");
  EXPECT_NEAR(both[1].ratio, bs * T / Hs, 1e-9);
  EXPECT_NE(both[0].text().find("diverges"), std::string::npos) << both[0].text();
}

// Each controller may have its own kd (control.pbvc.gains, control.pbsc.gains): the warning holds
// for both, the stricter deciding, and names the controller whose gain it is.
TEST(SamplePeriod, TheStricterControllersGainDecides) {
  const FrontHalf f = front_half(std::string(PCDGEN_SOURCE_DIR) + "/tests/tune/specs/vertical_coin_hand_chosen.yaml");
  const Model& model = f.model;
  const double Ih = parameter(model, "Ih");
  ASSERT_EQ(f.control.pbvc_gains.kd, f.control.kd);  // the spec sets no controller's own
  ASSERT_EQ(f.control.pbsc_gains.kd, f.control.kd);
  const double kd = f.control.kd[0], T = 0.5 * Ih / kd;  // the shared kd's ratio: 0.5
  ASSERT_TRUE(sample_period_warnings(model, f.decomposition, f.control, T).empty());
  for (const auto& [controller, factor] : {std::pair{"PBSC", 3.0}, {"PBVC", 4.0}}) {
    ControlTerms terms = f.control;
    (std::string(controller) == "PBSC" ? terms.pbsc_gains : terms.pbvc_gains).kd[0] = factor * kd;
    const auto w = sample_period_warnings(model, f.decomposition, terms, T);
    ASSERT_EQ(w.size(), 1u) << controller;
    EXPECT_EQ(w[0].gain, std::string("kd of ") + controller);
    EXPECT_NEAR(w[0].ratio, factor * kd * T / Ih, 1e-9);
  }
}

}  // namespace
}  // namespace pcdgen
