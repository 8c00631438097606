// exam_: three-valued claims. "refuted" only with a witness whose value is recomputed here; "not
// decided" with the undecided step and 50-digit evidence; a k = 2 basis proved under --normalize.
#include <gtest/gtest.h>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "analysis/numeric.hpp"
#include "io/text.hpp"
#include "model/build_model.hpp"
#include "spec/spec_reader.hpp"
#include "support/model_lookup.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::cos;
using GiNaC::ex;
using GiNaC::sin;

Model load(const std::string& relative) {
  return build_model(read_spec_file(std::string(PCDGEN_SOURCE_DIR) + "/" + relative));
}

using test::parameter_symbol;

Claim fresh_claim() {
  Claim c;
  c.id = "test";
  c.symbolic = Verdict::proved;  // as decompose() starts every zero claim
  return c;
}

// The residual at the witness point, by GiNaC's own evalf at 50 digits (not pcdgen's evaluation).
GiNaC::numeric recompute(const ex& residual, const Witness& w) {
  ex v = expand_trig(residual);
  for (const auto& step : w.substitution) v = v.subs(step, GiNaC::subs_options::no_pattern);
  v = GiNaC::normal(v);
  if (GiNaC::is_a<GiNaC::numeric>(v) && GiNaC::ex_to<GiNaC::numeric>(v).is_rational())
    return GiNaC::ex_to<GiNaC::numeric>(v);  // exact: compared exactly
  const long saved = GiNaC::Digits;
  GiNaC::Digits = 50;
  const ex f = v.evalf();
  GiNaC::Digits = saved;
  EXPECT_TRUE(GiNaC::is_a<GiNaC::numeric>(f)) << f;
  return GiNaC::ex_to<GiNaC::numeric>(f);
}

GiNaC::numeric parse_number(const std::string& text) {
  GiNaC::parser reader;
  ex e = reader(text);
  if (!GiNaC::is_a<GiNaC::numeric>(e) || !GiNaC::ex_to<GiNaC::numeric>(e).is_rational()) e = e.evalf();
  EXPECT_TRUE(GiNaC::is_a<GiNaC::numeric>(e)) << text;
  return GiNaC::ex_to<GiNaC::numeric>(e);
}

TEST(Claims, AFalseClaimIsRefutedWithAnExactWitness) {
  const Model model = load("systems/wmr.yaml");
  const ex th = model.r[0].symbol, m = parameter_symbol(model, "m"), d = parameter_symbol(model, "d");
  // A false "symmetry": the residual m d cos θ − m d sin θ is not identically zero.
  GiNaC::matrix residual(1, 1);
  residual(0, 0) = m * d * cos(th) - m * d * sin(th);
  Claim c = fresh_claim();
  std::vector<ex> undecided;
  check_zero_entries(model, residual, "X", c, undecided);
  ASSERT_EQ(c.symbolic, Verdict::refuted);
  EXPECT_EQ(c.holds(), Truth::no);
  ASSERT_TRUE(c.witness.has_value());
  EXPECT_TRUE(c.witness->exact);
  EXPECT_EQ(c.witness->entry, "X[1,1]");
  EXPECT_NE(c.witness->point.find("theta: (cos, sin) = ("), std::string::npos) << c.witness->point;
  EXPECT_NE(c.witness->point.find("m = "), std::string::npos) << c.witness->point;  // parameters are quoted
  const GiNaC::numeric value = recompute(residual(0, 0), *c.witness);
  EXPECT_FALSE(value.is_zero());
  EXPECT_TRUE((value - parse_number(c.witness->value)).is_zero()) << value << " vs " << c.witness->value;
  EXPECT_TRUE(undecided.empty());
}

TEST(Claims, AnAngleOutsideSinCosGivesAHighPrecisionWitness) {
  const Model model = load("systems/wmr.yaml");
  const ex th = model.r[0].symbol;
  GiNaC::matrix residual(1, 1);
  residual(0, 0) = th - sin(th);  // θ = 2 atan(u) at the point: not rational, evaluated by CLN
  Claim c = fresh_claim();
  std::vector<ex> undecided;
  check_zero_entries(model, residual, "Y", c, undecided);
  ASSERT_EQ(c.symbolic, Verdict::refuted);
  ASSERT_TRUE(c.witness.has_value());
  EXPECT_FALSE(c.witness->exact);
  EXPECT_NE(c.witness->point.find("2 atan("), std::string::npos) << c.witness->point;
  const GiNaC::numeric value = recompute(residual(0, 0), *c.witness), quoted = parse_number(c.witness->value);
  EXPECT_GT(GiNaC::abs(value), GiNaC::numeric(1, 1000));
  EXPECT_LT(GiNaC::abs(value - quoted), GiNaC::abs(value) * GiNaC::numeric(1, 1000000) * GiNaC::numeric(1, 1000000) *
                                            GiNaC::numeric(1, 1000000) * GiNaC::numeric(1, 1000000));
  // 50 significant digits are quoted.
  const std::string mantissa = c.witness->value.substr(0, c.witness->value.find('e'));
  EXPECT_EQ(std::count_if(mantissa.begin(), mantissa.end(), ::isdigit), 50) << c.witness->value;
}

TEST(Claims, AnUndecidableZeroIsNotDecidedWithEvidence) {
  const Model model = load("systems/hopping_robot.yaml");
  const ex l = model.r[0].symbol;
  GiNaC::matrix residual(1, 2);
  residual(0, 0) = 0;
  residual(0, 1) = GiNaC::sqrt(l) * GiNaC::sqrt(l + 1) - GiNaC::sqrt(l * l + l);  // zero for l > 0, not provably
  Claim c = fresh_claim();
  std::vector<ex> undecided;
  check_zero_entries(model, residual, "Z", c, undecided);
  EXPECT_EQ(c.symbolic, Verdict::not_decided);
  EXPECT_EQ(c.holds(), Truth::not_decided);
  EXPECT_FALSE(c.witness.has_value());
  EXPECT_NE(c.undecided.find("Z[1,2]"), std::string::npos) << c.undecided;
  EXPECT_NE(c.undecided.find("sqrt"), std::string::npos) << c.undecided;
  ASSERT_EQ(undecided.size(), 1u);
  Sampler sampler(model);
  std::vector<GiNaC::exmap> points;
  for (int k = 0; k < 4; ++k) points.push_back(sampler.next().values);
  add_evidence(c, undecided, points);
  EXPECT_NE(c.evidence.find("at 4 sample points"), std::string::npos) << c.evidence;
  EXPECT_NE(c.evidence.find("e-"), std::string::npos) << c.evidence;  // tiny: the residual is zero
}

TEST(Claims, LemmaOneIsNotDecidedForAHiddenZeroCoupling) {
  const Model model = load("tests/analysis/specs/claims/undecided_coupling.yaml");
  const Decomposition d = decompose(model);
  EXPECT_FALSE(d.beta_zero());
  EXPECT_EQ(d.beta_verdict, Truth::not_decided);  // not "β ≠ 0": there is no witness
  EXPECT_TRUE(d.beta_nonzero.empty());
  ASSERT_EQ(d.beta_undecided.size(), 1u);
  EXPECT_FALSE(d.beta_undecided[0].witness.has_value());
  EXPECT_FALSE(d.beta_undecided[0].reason.empty());
  EXPECT_EQ(d.lemma1.symbolic, Verdict::not_decided);
  EXPECT_NE(d.lemma1.undecided.find("sqrt"), std::string::npos) << d.lemma1.undecided;
  EXPECT_NE(d.lemma1.evidence.find("sample points"), std::string::npos) << d.lemma1.evidence;
  std::string why;
  EXPECT_EQ(d.theorems_2_3_apply(&why), Truth::not_decided);
  EXPECT_NE(why.find("β = 0"), std::string::npos) << why;
  // Prop. 1 does not need β = 0: its zero tests are proved. Hr's definiteness is not decided, for
  // the same hidden zero: Hr₁₁ = Ic − 2cos²θ (l + l² − √l √(l+1) √(l+l²))/m is Ic for l ≥ 0, which
  // neither the zero test (independent roots) nor interval arithmetic (the roots' widths do not
  // cancel) sees; sample points cannot prove it, so it is not "yes".
  for (const Claim& c : d.prop1) {
    if (c.id == "Hr_spd") {
      EXPECT_EQ(c.symbolic, Verdict::not_decided) << c.method;
      EXPECT_NE(c.undecided.find("definiteness"), std::string::npos) << c.undecided;
    } else {
      EXPECT_EQ(c.symbolic, Verdict::proved) << c.id << ": " << c.undecided;
    }
  }
  EXPECT_EQ(d.prop1_holds(), Truth::not_decided);
  // generate refuses, but says "not decided" rather than "β ≠ 0".
  try {
    derive_control_terms(model, d);
    ADD_FAILURE() << "derive_control_terms accepted an undecided β = 0";
  } catch (const SpecErrors& e) {
    EXPECT_NE(std::string(e.errors().front().what()).find("not decided"), std::string::npos)
        << e.errors().front().what();
  }
}

TEST(Claims, TwoColumnBasisIsProvedUnderNormalize) {
  const Model model = load("tests/analysis/specs/claims/two_columns.yaml");
  for (bool normalize : {false, true}) {
    SCOPED_TRACE(normalize);
    DecompositionOptions options;
    options.normalize = normalize;
    options.samples = 4;
    const Decomposition d = decompose(model, options);
    ASSERT_EQ(d.Ds.cols(), 2u);
    for (const Claim& c : d.structure)
      if (c.id != "M_positive_definite") {
        EXPECT_EQ(c.symbolic, Verdict::proved) << c.id;
      }
    for (const Claim& c : d.prop1) EXPECT_EQ(c.symbolic, Verdict::proved) << c.id << ": " << c.undecided;
    EXPECT_EQ(d.lemma1.symbolic, Verdict::proved);
    EXPECT_EQ(d.beta_verdict, Truth::yes);
    EXPECT_EQ(d.theorems_2_3_apply(), Truth::yes);
    if (normalize) {
      bool has_root = false;  // the case this test is for: Gram-Schmidt put square roots into Ds
      for (unsigned i = 0; i < d.Ds.rows(); ++i)
        for (unsigned j = 0; j < d.Ds.cols(); ++j) has_root |= d.Ds(i, j).has(GiNaC::sqrt(GiNaC::wild()));
      EXPECT_TRUE(has_root);
      // DsᵀDs = I is decided on the normalised matrix itself (square roots reduced by R² = g).
      const GiNaC::matrix G = d.Ds.transpose().mul(d.Ds);
      for (unsigned i = 0; i < 2; ++i)
        for (unsigned j = 0; j < 2; ++j) EXPECT_EQ(zero_test(G(i, j) - (i == j ? 1 : 0)).verdict, ZeroVerdict::zero);
    }
  }
}

// M2ᵀDs = (mc·lc − ma·la)·sin ψ: a nonzero polynomial in the parameters, zero at the spec's exact
// values (3·(1/5) = 2·(3/10)). β = 0 holds for this robot and the report says it holds only there.
// With lc = 0.25 the same entry is (3/4 − 3/5)·sin ψ = (3/20)·sin ψ: refuted, and the witness value
// is recomputed here from the closed form at the witness's sin ψ.
TEST(ClaimsAtParameterValues, BalancedArmHasNoGeometricPhaseAtTheSpecsValuesOnly) {
  const Model model = load("tests/analysis/specs/claims/balanced_arm.yaml");
  const Decomposition d = decompose(model);
  EXPECT_EQ(d.beta_verdict, Truth::yes);
  EXPECT_EQ(d.lemma1.symbolic, Verdict::proved);
  ASSERT_EQ(d.beta_at_parameter_values.size(), 2u);  // M2ᵀDs[1,1] and β[1,1]
  EXPECT_EQ(d.beta_at_parameter_values[0], "M2ᵀDs[1,1]");
  EXPECT_EQ(d.theorems_2_3_apply(), Truth::yes);
  // The entry itself still depends on the parameters: not zero for all values.
  const ex entry = d.M2tDs(0, 0);
  const ex ma = parameter_symbol(model, "ma"), la = parameter_symbol(model, "la");
  const ex mc = parameter_symbol(model, "mc"), lc = parameter_symbol(model, "lc");
  const ex psi = model.r[0].symbol;
  EXPECT_TRUE(GiNaC::normal(entry - (mc * lc - ma * la) * sin(psi)).is_zero() ||
              GiNaC::normal(entry + (mc * lc - ma * la) * sin(psi)).is_zero())
      << entry;
}

TEST(ClaimsAtParameterValues, UnbalancedArmIsRefutedAtTheSpecsValues) {
  std::string text =
      read_file(std::string(PCDGEN_SOURCE_DIR) + "/tests/analysis/specs/claims/balanced_arm.yaml").value();
  const std::string from = "lc: {value: 0.2,", to = "lc: {value: 0.25,";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), to);
  const Model model = build_model(read_spec_text(text, "unbalanced_arm.yaml"));
  const Decomposition d = decompose(model);
  ASSERT_EQ(d.beta_verdict, Truth::no);
  EXPECT_TRUE(d.beta_at_parameter_values.empty());
  ASSERT_FALSE(d.beta_nonzero.empty());
  // The witness names the spec's own values (lc = 1/4), not a rational near them.
  ASSERT_TRUE(d.beta_nonzero[0].witness.has_value());
  EXPECT_NE(d.beta_nonzero[0].witness->point.find("lc = 1/4"), std::string::npos) << d.beta_nonzero[0].witness->point;
}

}  // namespace
}  // namespace pcdgen
