// exam_: the exact singular sets (analysis/zero_set.hpp) on small hand-made spans, the limits
// that keep Singular from hanging an analysis, and the basis choice on a 2-D shape space.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdlib>

#include "analysis/decomposition.hpp"
#include "analysis/numeric.hpp"
#include "analysis/zero_set.hpp"
#include "model/build_model.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen {
namespace {

// ẋ3 = a ẋ1 + b ẋ2 with a, b shape coordinates: pivoting on a (or b) gives a Ds that degenerates
// at a = 0 (b = 0) where As = [a, b, 1] is regular; the constant coefficient must be the pivot.
const char* const plane_spec = R"(
system: plane
parameters: {m: 1.0}
coordinates: {s: [x1, x2, x3], r: [a, b]}
kinetic_energy: m/2*(dx1^2 + dx2^2 + dx3^2 + da^2 + db^2)
constraints: [a*dx1 + b*dx2 + dx3]
bounds: {a: [-1, 1], b: [-1, 1]}
)";

Model plane() { return build_model(read_spec_text(plane_spec, "plane.yaml")); }

// The span of two vectors in the plane (a, b) ↦ columns (a, b) and (b, -a): rank drops only at the
// origin, which no gcd of the minors (a² + b², up to sign) can show as an isolated real point.
RankDropProblem origin_problem(const Model& m) {
  const GiNaC::ex a = m.r[0].symbol, b = m.r[1].symbol;
  RankDropProblem p;
  p.columns = {{a, b}, {b, -a}};
  p.dimension = 2;
  p.shape = {0, 1};
  return p;
}

TEST(ZeroSet, TheOriginOfTwoShapeCoordinatesIsOneRealPoint) {
  const Model m = plane();
  const auto sets = rank_drop_sets(m, {origin_problem(m)});
  ASSERT_EQ(sets.size(), 1u);
  ASSERT_EQ(sets[0].status, ZeroSetStatus::computed) << sets[0].reason;
  ASSERT_EQ(sets[0].components.size(), 1u);
  const ZeroSetComponent& c = sets[0].components[0];
  EXPECT_EQ(c.dimension, 0);  // the real radical of a² + b² is (a, b)
  EXPECT_EQ(c.real_points, std::vector<std::string>{"a = 0, b = 0"});
  EXPECT_TRUE(c.confirmed) << c.check;
}

TEST(ZeroSet, ATimeLimitEndsInNotComputedNotInAHang) {
  const Model m = plane();
  ZeroSetOptions quick;
  quick.seconds = 1e-3;
  const auto sets = rank_drop_sets(m, {origin_problem(m)}, quick);
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(sets[0].status, ZeroSetStatus::not_computed);
  EXPECT_NE(sets[0].reason.find("did not finish"), std::string::npos) << sets[0].reason;
  EXPECT_TRUE(sets[0].components.empty());
}

TEST(ZeroSet, WithoutSingularTheSetsAreNotComputedAndSaySo) {
  const Model m = plane();
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  setenv("PATH", "/nonexistent", 1);
  const auto sets = rank_drop_sets(m, {origin_problem(m)});
  setenv("PATH", saved.c_str(), 1);
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(sets[0].status, ZeroSetStatus::not_computed);
  EXPECT_NE(sets[0].reason.find("Singular could not be run"), std::string::npos) << sets[0].reason;
}

// Minors beyond the expanded-terms limit are not given to Singular: (1 + a + b)^40 and
// (1 + a - b)^40 on the diagonal make a 2×2 minor of degree 80 in a, b, at most C(82, 2) = 3321
// monomials (and 2·861² by Leibniz), over the default limit of 2000. The set is not empty (the
// minor (1 + a + b)^40 (1 + a - b)^40 - ab vanishes at a = -1, b = 0), so "computed" with no
// components would be false: the answer must be "not computed", with the estimate.
TEST(ZeroSet, MinorsEstimatedBeyondTheLimitAreNotComputedWithTheEstimate) {
  const Model m = plane();
  const GiNaC::ex a = m.r[0].symbol, b = m.r[1].symbol;
  RankDropProblem p = origin_problem(m);
  p.columns = {{GiNaC::pow(1 + a + b, 40), a}, {b, GiNaC::pow(1 + a - b, 40)}};
  const auto sets = rank_drop_sets(m, {p});
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(sets[0].status, ZeroSetStatus::not_computed);
  EXPECT_NE(sets[0].reason.find("too large: its maximal minors would have up to about 3321 terms"), std::string::npos)
      << sets[0].reason;
  EXPECT_NE(sets[0].reason.find("limit expanded-terms = 2000"), std::string::npos) << sets[0].reason;
  EXPECT_TRUE(sets[0].components.empty());
}

TEST(ZeroSet, EntriesOutsideTheRingAreNotComputedWithTheReason) {
  const Model m = plane();
  RankDropProblem p = origin_problem(m);
  p.columns[0][0] = GiNaC::sqrt(m.r[0].symbol);
  const auto sets = rank_drop_sets(m, {p});
  EXPECT_EQ(sets[0].status, ZeroSetStatus::not_computed);
  EXPECT_NE(sets[0].reason.find("not polynomial"), std::string::npos) << sets[0].reason;
}

TEST(NullSpaceBasis, TheConstantPivotIsChosenAndDsHasFullRankOnTheOtherChoicesDegeneracySets) {
  const Model m = plane();
  const Decomposition d = decompose(m);
  ASSERT_EQ(d.Ds.cols(), 2u);
  EXPECT_EQ(d.basis_validity[0], BasisValidity::everywhere) << d.basis_reason[0];
  EXPECT_EQ(d.basis_valid(), Truth::yes);
  // Pivot on a degenerates on a = 0, pivot on b on b = 0: check the chosen Ds on both lines.
  for (int line = 0; line < 2; ++line)
    for (double t : {-0.9, -0.3, 0.0, 0.4, 1.0}) {
      GiNaC::exmap at = m.parameter_values();
      at[m.r[line].symbol] = 0;
      at[m.r[1 - line].symbol] = t;
      const Eigen::MatrixXd Ds = evaluate(d.Ds, at);
      EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(Ds).rank(), 2) << "line " << line << " at " << t;
    }
}

}  // namespace
}  // namespace pcdgen
