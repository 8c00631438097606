// Sec. IV-D's structure (analysis/parameter_uncertainty.hpp) on variants of systems/wmr.yaml with
// different parameters marked uncertain, against hand derivations: for the WMR, νs is the forward
// speed and ν̇ = (F + m d ω²)/m, so Qsr = −m d ω, affine in m and Ic (∂Qsr/∂m = −d ω, ∂Qsr/∂Ic = 0),
// not in (m, d) together (m·d); the wheel radius enters SᵀB; a gravity-like potential m g x enters
// Sᵀ(τ0 − ∂V/∂q). And the spec reader's errors for the `uncertain` key.
#include <gtest/gtest.h>

#include <string>

#include "analysis/front_half.hpp"
#include "analysis/numeric.hpp"
#include "analysis/parameter_uncertainty.hpp"
#include "spec/diagnostic.hpp"
#include "support/golden.hpp"

namespace pcdgen {
namespace {

const std::string kWmr = test::read_whole_file(std::string(PCDGEN_SOURCE_DIR) + "/systems/wmr.yaml");

// wmr.yaml with `uncertain: 0.5` added to the named parameters' entries (and `extra` replacing
// the kinetic energy line's successor, when given).
std::string wmr_with_uncertain(const std::vector<std::string>& names) {
  std::string text = kWmr;
  for (const std::string& name : names) {
    const std::string key = "\n  " + name + ":";
    const std::size_t at = text.find(key);
    EXPECT_NE(at, std::string::npos) << name;
    const std::size_t close = text.find("}", at);
    text.insert(close, ", uncertain: 0.5");
  }
  return text;
}

UncertaintyStructure uncertainty_of(const std::string& text) {
  const FrontHalf f = front_half_of_text(text, "wmr-variant.yaml");
  return derive_uncertainty(f.model, f.decomposition, f.control);
}

TEST(ParameterUncertainty, MassAndInertiaOfTheWmrAreAffineWithTheHandDerivedSlope) {
  const FrontHalf f = front_half_of_text(wmr_with_uncertain({"m", "Ic"}), "wmr-variant.yaml");
  const UncertaintyStructure u = derive_uncertainty(f.model, f.decomposition, f.control);
  ASSERT_EQ(u.verdict, Truth::yes) << u.reason;
  ASSERT_EQ(u.parameters.size(), 2u);
  ASSERT_EQ(u.dQsr.size(), 2u);
  // ∂Qsr/∂m = −d ω and ∂Qsr/∂Ic = 0, at a few numeric points.
  GiNaC::exmap at = f.model.parameter_values();
  const GiNaC::symbol theta = f.model.r[0].symbol, omega = f.model.dr[0].symbol;
  for (const double w : {-1.3, 0.4, 2.0}) {
    at[theta] = 0.7;
    at[omega] = w;
    at[f.model.ds[0].symbol] = std::cos(0.7) * 0.3;
    at[f.model.ds[1].symbol] = std::sin(0.7) * 0.3;
    EXPECT_NEAR(evaluate(u.dQsr[0](0, 0), at), -0.1 * w, 1e-12);  // d = 0.1
    EXPECT_NEAR(evaluate(u.dQsr[1](0, 0), at), 0.0, 1e-15);
  }
}

TEST(ParameterUncertainty, AProductOfTwoUncertainParametersIsNotLinear) {
  const UncertaintyStructure u = uncertainty_of(wmr_with_uncertain({"m", "d"}));
  EXPECT_EQ(u.verdict, Truth::no);
  EXPECT_FALSE(u.available());
  EXPECT_NE(u.reason.find("is not linear in 'm' and 'd'"), std::string::npos) << u.reason;
}

TEST(ParameterUncertainty, AnUncertainWheelRadiusMakesTheAllocationUncertain) {
  const UncertaintyStructure u = uncertainty_of(wmr_with_uncertain({"rw"}));
  EXPECT_EQ(u.verdict, Truth::no);
  EXPECT_NE(u.reason.find("StB depends on the uncertain parameter 'rw'"), std::string::npos) << u.reason;
}

TEST(ParameterUncertainty, AnUncertainMassInThePotentialMakesTheKnownForcesUncertain) {
  std::string text = wmr_with_uncertain({"m"});
  const std::string anchor = "constraints:";
  text.insert(text.find(anchor), "potential_energy: m*9.81*x\n");
  const UncertaintyStructure u = uncertainty_of(text);
  EXPECT_EQ(u.verdict, Truth::no);
  EXPECT_NE(u.reason.find("St(tau0 - dV/dq) depends on the uncertain parameter 'm'"), std::string::npos) << u.reason;
}

TEST(ParameterUncertainty, AGeometricPhaseIsRefused) {
  // The free body with an offset centre of mass has β ≠ 0 (tests/analysis/specs/new_systems):
  // without eqs. (9)-(10) there is no Sec. IV-D argument, whatever Qsr looks like.
  std::string text = test::read_whole_file(std::string(PCDGEN_SOURCE_DIR) +
                                           "/tests/analysis/specs/new_systems/free_body_offset_com.yaml");
  const std::string from = "description: mass}";
  text.replace(text.find(from), from.size(), "description: mass, uncertain: 0.5}");
  const FrontHalf f = front_half_of_text(text, "free-body.yaml", FrontHalfOptions::analysis());
  ASSERT_EQ(f.decomposition.beta_verdict, Truth::no);
  const UncertaintyStructure u = derive_uncertainty(f.model, f.decomposition, ControlTerms{});
  EXPECT_EQ(u.verdict, Truth::no);
  EXPECT_NE(u.reason.find("geometric phase is not zero"), std::string::npos) << u.reason;
}

TEST(ParameterUncertainty, NothingMarkedIsNotAvailable) {
  const UncertaintyStructure u = uncertainty_of(kWmr);
  EXPECT_TRUE(u.parameters.empty());
  EXPECT_FALSE(u.available());
}

// The reader's and the model builder's errors name the file, line and problem.
std::string error_of(const std::string& text) {
  try {
    front_half_of_text(text, "bad.yaml");
  } catch (const SpecError& e) {
    return e.what();
  } catch (const SpecErrors& e) {
    return e.what();
  }
  return "";
}

TEST(ParameterUncertainty, BadBoundsAreClearErrors) {
  auto with = [](const std::string& entry) {
    std::string text = kWmr;
    const std::string from = "description: mass}";
    text.replace(text.find(from), from.size(), "description: mass, uncertain: " + entry + "}");
    return text;
  };
  EXPECT_NE(error_of(with("1.5")).find("must lie in (0, 1)"), std::string::npos);
  EXPECT_NE(error_of(with("[2, 1]")).find("needs lower < upper"), std::string::npos);
  EXPECT_NE(error_of(with("[1, 2, 3]")).find("is [lower, upper] or a fraction"), std::string::npos);
  const std::string outside = error_of(with("[1.5, 2]"));
  EXPECT_NE(outside.find("bad.yaml:6:"), std::string::npos) << outside;
  EXPECT_NE(outside.find("lies outside its uncertain bounds [1.5, 2]"), std::string::npos) << outside;
  std::string gain = kWmr;
  gain.replace(gain.find("ks: 10"), 6, "ks: {value: 10, uncertain: 0.5}");
  EXPECT_NE(error_of(gain), "");  // a gain is the controller's own, never uncertain
}

}  // namespace
}  // namespace pcdgen
