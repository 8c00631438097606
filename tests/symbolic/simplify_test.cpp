// exam_: known answers for the exact zero test and the simplifier.
#include "symbolic/simplify.hpp"

#include <gtest/gtest.h>

namespace pcdgen {
namespace {

using GiNaC::cos;
using GiNaC::ex;
using GiNaC::pow;
using GiNaC::sin;

TEST(ZeroTest, PythagoreanIdentityIsZero) {
  GiNaC::symbol t("t"), a("a");
  EXPECT_TRUE(is_zero_exactly(pow(sin(t), 2) + pow(cos(t), 2) - 1));
  EXPECT_TRUE(is_zero_exactly(a * pow(sin(t), 4) - a * pow(cos(t), 4) + a * pow(cos(t), 2) - a * pow(sin(t), 2)));
}

TEST(ZeroTest, MultipleAngleAndSumFormulasAreZero) {
  GiNaC::symbol t("t"), u("u");
  EXPECT_TRUE(is_zero_exactly(sin(2 * t) - 2 * sin(t) * cos(t)));
  EXPECT_TRUE(is_zero_exactly(cos(3 * t) - (4 * pow(cos(t), 3) - 3 * cos(t))));
  EXPECT_TRUE(is_zero_exactly(sin(t + u) - sin(t) * cos(u) - cos(t) * sin(u)));
  EXPECT_TRUE(is_zero_exactly(GiNaC::tan(t) * cos(t) - sin(t)));
}

TEST(ZeroTest, RationalFunctionsAreDecided) {
  GiNaC::symbol x("x"), y("y");
  EXPECT_TRUE(is_zero_exactly(1 / (x - y) - 1 / (y - x) - 2 / (x - y)));
  EXPECT_FALSE(is_zero_exactly(1 / (x - y) + 1 / (y - x) + 1 / (x + y)));
}

TEST(ZeroTest, NonzeroExpressionsAreNotZero) {
  GiNaC::symbol t("t");
  EXPECT_FALSE(is_zero_exactly(pow(sin(t), 2) - pow(cos(t), 2)));
  EXPECT_FALSE(is_zero_exactly(sin(t) - cos(t)));
  EXPECT_FALSE(is_zero_exactly(sin(2 * t) - sin(t)));
  // 1e-30 is exact (a rational), so it is not zero.
  EXPECT_FALSE(is_zero_exactly(ex(GiNaC::numeric(1, 1000000)) * GiNaC::numeric(1, 1000000)));
}

// The three-valued test: zero is a proof, nonzero a decision in the class of rational functions
// of symbols and sin/cos of symbols, and everything else is undecided with the reason.
TEST(ZeroVerdict, TrigonometricIdentitiesAreZero) {
  GiNaC::symbol t("t"), u("u"), a("a");
  EXPECT_EQ(zero_test(pow(sin(t), 2) + pow(cos(t), 2) - 1).verdict, ZeroVerdict::zero);
  EXPECT_EQ(zero_test(a * sin(t + u) - a * sin(t) * cos(u) - a * cos(t) * sin(u)).verdict, ZeroVerdict::zero);
}

TEST(ZeroVerdict, SquareRootsOfAnOrthonormalisedBasisReduceToZero) {
  // The unit vector of --normalize for the vertical coin, [ρ cos θ, ρ sin θ, 1]/sqrt(ρ² + 1): uᵀu = 1.
  GiNaC::symbol t("theta"), rho("rho"), l("l"), dl("dl");
  const ex n = GiNaC::sqrt(pow(rho, 2) + 1);
  const ex u0 = rho * cos(t) / n, u1 = rho * sin(t) / n, u2 = 1 / n;
  EXPECT_EQ(zero_test(u0 * u0 + u1 * u1 + u2 * u2 - 1).verdict, ZeroVerdict::zero);
  EXPECT_TRUE(is_zero_exactly(u0 * u0 + u1 * u1 + u2 * u2 - 1));
  // The time derivative of l/sqrt(l² + 1), as Ḣs of a normalised basis has it.
  const ex g = pow(l, 2) + 1;
  const ex x = l / GiNaC::sqrt(g);
  EXPECT_EQ(zero_test(x.diff(l) * dl - dl / pow(g, GiNaC::numeric(3, 2))).verdict, ZeroVerdict::zero);
  // sqrt(g)³/g = sqrt(g) with g depending on an angle: R² = g and sin² + cos² = 1 together.
  const ex h = 2 + sin(t);
  EXPECT_EQ(
      zero_test(pow(h, GiNaC::numeric(3, 2)) / h - GiNaC::sqrt(2 + sin(t) * (pow(sin(t), 2) + pow(cos(t), 2)))).verdict,
      ZeroVerdict::zero);
}

TEST(ZeroVerdict, NonzeroIsDecidedOnlyInTheRationalTrigonometricClass) {
  GiNaC::symbol t("t"), x("x"), y("y");
  EXPECT_EQ(zero_test(sin(t) - cos(t)).verdict, ZeroVerdict::nonzero);
  EXPECT_EQ(zero_test(pow(sin(t), 2) - pow(cos(t), 2)).verdict, ZeroVerdict::nonzero);
  EXPECT_EQ(zero_test(1 / (x - y) + 1 / (y - x) + 1 / (x + y)).verdict, ZeroVerdict::nonzero);
  EXPECT_EQ(zero_test(t - sin(t)).verdict, ZeroVerdict::nonzero);  // t and sin t are independent functions
}

TEST(ZeroVerdict, OtherAtomsAreUndecidedWithTheReason) {
  GiNaC::symbol t("t"), x("x"), y("y");
  const ZeroTest e = zero_test(GiNaC::exp(x) - 1);
  EXPECT_EQ(e.verdict, ZeroVerdict::undecided);
  EXPECT_NE(e.reason.find("exp(x)"), std::string::npos) << e.reason;
  EXPECT_FALSE(is_zero_exactly(GiNaC::exp(x) - 1));
  // Identically zero for x, y > 0, but not by R² = g alone: undecided, never "nonzero".
  const ZeroTest r = zero_test(GiNaC::sqrt(x) * GiNaC::sqrt(y) - GiNaC::sqrt(x * y));
  EXPECT_EQ(r.verdict, ZeroVerdict::undecided);
  EXPECT_NE(r.reason.find("sqrt"), std::string::npos) << r.reason;
  // sin(t/2) is not an independent atom next to sin(t): this zero is not seen, and not called nonzero.
  const ZeroTest h = zero_test(sin(t) - 2 * sin(t / 2) * cos(t / 2));
  EXPECT_EQ(h.verdict, ZeroVerdict::undecided);
  EXPECT_NE(h.reason.find("compound angle"), std::string::npos) << h.reason;
  // A floating-point coefficient makes "nonzero" meaningless.
  EXPECT_EQ(zero_test(ex(GiNaC::numeric(0.1)) * x - ex(GiNaC::numeric(1, 10)) * x).verdict, ZeroVerdict::undecided);
}

TEST(Simplify, PythagoreanSumsCollapse) {
  GiNaC::symbol t("t"), r("rho"), m("m");
  const ex e = simplify(m * pow(r, 2) * pow(cos(t), 2) + m * pow(r, 2) * pow(sin(t), 2));
  EXPECT_TRUE((e - m * pow(r, 2)).expand().is_zero()) << e;
}

TEST(Simplify, ResultEqualsInput) {
  GiNaC::symbol t("t"), x("x");
  const ex input = (pow(x, 2) - 1) / (x - 1) + sin(t) * pow(cos(t), 2) + pow(sin(t), 3);
  EXPECT_TRUE(is_zero_exactly(simplify(input) - input));
}

}  // namespace
}  // namespace pcdgen
