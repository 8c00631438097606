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
