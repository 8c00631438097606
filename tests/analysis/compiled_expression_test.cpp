// exam_: compiled expressions (analysis/compiled_expression.hpp) against GiNaC's own evalf, on
// the expression forms the spec language produces, at seeded random points.
#include "analysis/compiled_expression.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

namespace pcdgen {
namespace {

using GiNaC::ex;

double reference(const ex& e, const GiNaC::exmap& at) {
  return GiNaC::ex_to<GiNaC::numeric>(e.subs(at).evalf()).to_double();
}

TEST(CompiledExpression, AgreesWithGiNaCEvaluation) {
  GiNaC::symbol x("x"), y("y"), l("l");
  const std::vector<ex> cases = {
      GiNaC::numeric(3, 7) * x + y,
      GiNaC::sin(x) * GiNaC::cos(y) - GiNaC::pow(GiNaC::sin(x + y), 2),
      GiNaC::pow(l, 2) / (1 + GiNaC::pow(x, 4)) - GiNaC::pow(l, -3),
      GiNaC::sqrt(1 + x * x) + GiNaC::pow(2 + y * y, GiNaC::numeric(3, 2)),
      GiNaC::exp(-x * y) * GiNaC::log(2 + GiNaC::cos(l)) + GiNaC::tan(x / 3),
      GiNaC::Pi * x - 2 * GiNaC::Pi * GiNaC::pow(GiNaC::sin(l), 3) * GiNaC::cos(l),
      (x - y) * (x - y) + GiNaC::sin(x - y),  // shared subexpressions
      ex(0),
      ex(GiNaC::numeric(-5, 2)),
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.5, 1.5), positive(0.3, 2.0);
  for (const ex& e : cases) {
    const CompiledExpression f(e, {x, y, l});
    for (int k = 0; k < 50; ++k) {
      const double v[3] = {unit(rng), unit(rng), positive(rng)};
      const double expected = reference(e, {{x, v[0]}, {y, v[1]}, {l, v[2]}});
      EXPECT_NEAR(f(v), expected, 1e-12 * (1 + std::abs(expected))) << e;
    }
  }
}

TEST(CompiledExpression, RejectsSymbolsOutsideTheVariableList) {
  GiNaC::symbol x("x"), z("z");
  EXPECT_THROW(CompiledExpression(x + z, {x}), std::invalid_argument);
}

TEST(CompiledMatrix, FillsColumnMajor) {
  GiNaC::symbol x("x");
  GiNaC::matrix m = {{x, 2 * x}, {GiNaC::pow(x, 2), 1}};
  const CompiledMatrix c(m, {x});
  double out[4];
  const double at[1] = {3.0};
  c.evaluate(at, out);
  EXPECT_DOUBLE_EQ(out[0], 3.0);  // (0, 0)
  EXPECT_DOUBLE_EQ(out[1], 9.0);  // (1, 0)
  EXPECT_DOUBLE_EQ(out[2], 6.0);  // (0, 1)
  EXPECT_DOUBLE_EQ(out[3], 1.0);  // (1, 1)
}

}  // namespace
}  // namespace pcdgen
