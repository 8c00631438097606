// exam_: the paper's closed forms (Sec. V) for the spec files in systems/, and the verdicts
// for every system. Expected values are typed in from the paper, not taken from pcdgen.
#include <gtest/gtest.h>
#include <algorithm>

#include "analysis/front_half.hpp"
#include "support/model_lookup.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::cos;
using GiNaC::ex;
using GiNaC::pow;
using GiNaC::sin;

struct Analysed {
  Model model;
  Decomposition d;
};

// `normalize`: the orthonormal basis of --normalize, with 4 sample points per check (enough here,
// and quicker).
Analysed analyse_file(const std::string& name, bool normalize = false) {
  DecompositionOptions options;
  if (normalize) {
    options.normalize = true;
    options.samples = 4;
  }
  FrontHalf f = front_half(std::string(PCDGEN_SOURCE_DIR) + "/systems/" + name, FrontHalfOptions::analysis(options));
  return {std::move(f.model), std::move(f.decomposition)};
}

Analysed analyse_text(const std::string& text) {
  FrontHalf f = front_half_of_text(text, "inline.yaml", FrontHalfOptions::analysis());
  return {std::move(f.model), std::move(f.decomposition)};
}

using test::parameter_symbol;

// Column `col` of D is a nonzero multiple of `expected` (all 2x2 minors vanish).
void expect_proportional(const GiNaC::matrix& D, unsigned col, const std::vector<ex>& expected) {
  ASSERT_EQ(D.rows(), expected.size());
  bool nonzero = false;
  for (unsigned i = 0; i < D.rows(); ++i) {
    nonzero |= !is_zero_exactly(D(i, col));
    for (unsigned j = i + 1; j < D.rows(); ++j)
      EXPECT_TRUE(is_zero_exactly(D(i, col) * expected[j] - D(j, col) * expected[i]))
          << "rows " << i << "," << j << ": " << D(i, col) << " vs " << expected[i];
  }
  EXPECT_TRUE(nonzero);
}

const char* kPaperSystems[] = {"hopping_robot.yaml", "vertical_coin.yaml", "wmr.yaml", "wmr_formation4.yaml",
                               "wmr_experiment3.yaml"};

// Every claim is proved (not merely "not refuted"), with the exact null-space basis and with the
// orthonormalised one of --normalize, whose entries carry square roots (hopping robot, coin).
void expect_all_proved(const Decomposition& d) {
  EXPECT_EQ(d.structure_ok(), Truth::yes);
  for (const Claim& c : d.structure)
    if (c.id != "M_positive_definite") {
      EXPECT_EQ(c.symbolic, Verdict::proved) << c.id << ": " << c.undecided;
    }
  EXPECT_TRUE(d.beta_zero());
  EXPECT_EQ(d.beta_verdict, Truth::yes);
  for (unsigned i = 0; i < d.beta.rows(); ++i)
    for (unsigned j = 0; j < d.beta.cols(); ++j) EXPECT_TRUE(is_zero_exactly(d.beta(i, j)));
  EXPECT_EQ(d.lemma1.symbolic, Verdict::proved) << d.lemma1.undecided;
  EXPECT_EQ(d.lemma1.holds(), Truth::yes);
  for (const Claim& c : d.prop1) {
    EXPECT_EQ(c.symbolic, Verdict::proved) << c.statement << ": " << c.undecided;
    EXPECT_EQ(c.holds(), Truth::yes) << c.statement;
  }
  EXPECT_EQ(d.theorems_2_3_apply(), Truth::yes);
}

TEST(PaperSystems, EveryPaperSystemHasNoGeometricPhaseAndSatisfiesProp1) {
  for (const char* name : kPaperSystems) {
    SCOPED_TRACE(name);
    expect_all_proved(analyse_file(name).d);
  }
}

TEST(PaperSystems, EveryPaperSystemIsProvedWithTheNormalisedBasis) {
  for (const char* name : kPaperSystems) {
    SCOPED_TRACE(name);
    const Decomposition d = analyse_file(name, true).d;
    ASSERT_TRUE(d.normalized);
    expect_all_proved(d);
  }
}

TEST(PaperSystems, HoppingRobotNullSpaceAndInertias) {
  const Analysed a = analyse_file("hopping_robot.yaml");
  const ex Ib = parameter_symbol(a.model, "Ib"), ml = parameter_symbol(a.model, "ml"), l = a.model.r[0].symbol;
  expect_proportional(a.d.Ds, 0, {ml * pow(l, 2), -Ib});  // Sec. V-A: Ds = [ml l²; −Ib]/It
  // With Ds = [ml l²; −Ib] exactly: Hs = DsᵀM1Ds = Ib ml l² (Ib + ml l²); Hr = M3 = ml.
  EXPECT_TRUE(is_zero_exactly(a.d.Hs(0, 0) - Ib * ml * pow(l, 2) * (Ib + ml * pow(l, 2))));
  EXPECT_TRUE(is_zero_exactly(a.d.Hr(0, 0) - ml));
  // The paper's Coriolis matrix (Sec. V-A).
  const ex dl = a.model.dr[0].symbol, dthl = a.model.ds[1].symbol;
  GiNaC::matrix C = {{0, 0, 0}, {0, ml * l * dl, ml * l * dthl}, {0, -ml * l * dthl, 0}};
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) EXPECT_TRUE(is_zero_exactly(a.d.C(i, j) - C(i, j))) << i << j;
}

TEST(PaperSystems, VerticalCoinNullSpace) {
  const Analysed a = analyse_file("vertical_coin.yaml");
  const ex rho = parameter_symbol(a.model, "rho"), th = a.model.r[0].symbol;
  expect_proportional(a.d.Ds, 0, {rho * cos(th), rho * sin(th), 1});  // Sec. V-B
  EXPECT_TRUE(
      is_zero_exactly(a.d.Hs(0, 0) - (parameter_symbol(a.model, "m") * pow(rho, 2) + parameter_symbol(a.model, "J"))));
  for (unsigned i = 0; i < 4; ++i)
    for (unsigned j = 0; j < 4; ++j) EXPECT_TRUE(a.d.C(i, j).is_zero());  // constant M: C = 0
}

TEST(PaperSystems, WmrInertiaIsEquation34AndM2tDsVanishes) {
  const Analysed a = analyse_file("wmr.yaml");
  const ex m = parameter_symbol(a.model, "m"), d = parameter_symbol(a.model, "d"), I = parameter_symbol(a.model, "Ic"),
           th = a.model.r[0].symbol;
  const GiNaC::matrix M34 = {
      {m, 0, -m * d * sin(th)}, {0, m, m * d * cos(th)}, {-m * d * sin(th), m * d * cos(th), I + m * pow(d, 2)}};
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) EXPECT_TRUE(is_zero_exactly(a.model.M(i, j) - M34(i, j)));
  expect_proportional(a.d.Ds, 0, {cos(th), sin(th)});  // eq. (35)
  // Independent: M12ᵀ [cos θ; sin θ] from eq. (34) vanishes, and so does pcdgen's M2ᵀDs.
  EXPECT_TRUE(is_zero_exactly(M34(0, 2) * cos(th) + M34(1, 2) * sin(th)));
  EXPECT_TRUE(is_zero_exactly(a.d.M2tDs(0, 0)));
}

TEST(PaperSystems, FormationIsBlockDiagonalWithOneBlockPerRobot) {
  const Analysed a = analyse_file("wmr_formation4.yaml");
  ASSERT_EQ(a.d.blocks.size(), 4u);
  ASSERT_EQ(a.d.Ds.rows(), 8u);
  ASSERT_EQ(a.d.Ds.cols(), 4u);
  for (unsigned k = 0; k < 4; ++k) {
    const ex th = a.model.r[k].symbol;
    for (unsigned i = 0; i < 8; ++i) {
      const ex expected = i == 2 * k ? cos(th) : i == 2 * k + 1 ? sin(th) : ex(0);
      EXPECT_TRUE(is_zero_exactly(a.d.Ds(i, k) - expected)) << i << "," << k << ": " << a.d.Ds(i, k);
    }
    EXPECT_EQ(a.model.s[2 * k].name, "x" + std::to_string(k + 1));
    EXPECT_EQ(a.model.r[k].name, "theta" + std::to_string(k + 1));
  }
  // Per-agent parameters: agent 2 is (m, I, d) = (2, 0.4, 0.25).
  const auto m2 = std::find_if(a.model.parameters.begin(), a.model.parameters.end(),
                               [](const auto& p) { return p.name.name == "m2"; });
  ASSERT_NE(m2, a.model.parameters.end()) << "the formation has no stacked parameter m2";
  EXPECT_DOUBLE_EQ(m2->value, 2.0);
}

// A WMR variant with a constant coupling M13 = a: M2ᵀDs = a cos θ ≠ 0, so β ≠ 0 and, from eq. (7),
// β = −Ds (DsᵀM1Ds)⁻¹ DsᵀM2 = −(a cos θ / m) [cos θ; sin θ].
TEST(PaperSystems, GeometricPhaseIsDetectedForAConstantCoupling) {
  const Analysed a = analyse_text(R"(
system: wmr_coupled
parameters: {m: 1.0, Ic: 0.1, a: 0.3}
coordinates: {s: [x, y], r: [theta]}
kinetic_energy: m/2*(dx^2 + dy^2) + a*dx*dtheta + Ic/2*dtheta^2
constraints: [sin(theta)*dx - cos(theta)*dy]
)");
  const ex m = parameter_symbol(a.model, "m"), c = parameter_symbol(a.model, "a"), th = a.model.r[0].symbol;
  EXPECT_FALSE(a.d.beta_zero());
  EXPECT_EQ(a.d.beta_verdict, Truth::no);  // refuted with a witness, not merely undecided
  ASSERT_EQ(a.d.beta_nonzero.size(), 1u);
  // The finding as data: the entry (row θ, column νs1) of M2ᵀDs = [a, 0]·[cos θ; sin θ] = a cos θ.
  const Finding& f = a.d.beta_nonzero[0];
  EXPECT_EQ(f.matrix, "M2ᵀDs");
  EXPECT_EQ(f.row, 0u);
  EXPECT_EQ(f.column, 0u);
  EXPECT_EQ(f.row_name, "theta");
  EXPECT_EQ(f.column_name, "νs1");
  EXPECT_TRUE(is_zero_exactly(f.value - c * cos(th)));
  ASSERT_TRUE(f.witness.has_value());
  EXPECT_TRUE(f.reason.empty());
  EXPECT_EQ(finding_text(f).rfind("(M2ᵀDs)[1,1] = ", 0), 0u) << finding_text(f);
  EXPECT_TRUE(is_zero_exactly(a.d.beta(0, 0) + c * pow(cos(th), 2) / m));
  EXPECT_TRUE(is_zero_exactly(a.d.beta(1, 0) + c * cos(th) * sin(th) / m));
  EXPECT_EQ(a.d.lemma1.holds(), Truth::yes);  // the equivalence itself is confirmed
  EXPECT_EQ(a.d.prop1_holds(), Truth::yes);   // Prop. 1 holds with or without geometric phase
  EXPECT_EQ(a.d.theorems_2_3_apply(), Truth::no);
}

TEST(PaperSystems, NormalisedBasisIsOrthonormal) {
  const Analysed a = analyse_file("vertical_coin.yaml", true);
  const Decomposition& d = a.d;
  const GiNaC::matrix DtD = d.Ds.transpose().mul(d.Ds);
  EXPECT_TRUE(is_zero_exactly(DtD(0, 0) - 1));
  EXPECT_EQ(d.prop1_holds(), Truth::yes);
  EXPECT_TRUE(d.beta_zero());
}

}  // namespace
}  // namespace pcdgen
