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

// Zeros are not stored: the output is zero-filled, and the nonzeros come out column-major.
TEST(CompiledMatrix, StoresOnlyTheNonzeroEntries) {
  GiNaC::symbol x("x");
  GiNaC::matrix m(3, 2);
  m(2, 0) = GiNaC::sin(x);
  m(0, 1) = 5 * x;
  const CompiledMatrix c(m, {x});
  EXPECT_EQ(c.nonzeros(), 2u);
  double out[6] = {7, 7, 7, 7, 7, 7};
  const double at[1] = {0.5};
  c.evaluate(at, out);
  const double expected[6] = {0, 0, std::sin(0.5), 2.5, 0, 0};
  for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(out[k], expected[k]) << k;
  std::vector<Eigen::Triplet<double>> entries;
  c.evaluate_nonzeros(at, entries);
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].row(), 2);
  EXPECT_EQ(entries[0].col(), 0);
  EXPECT_DOUBLE_EQ(entries[0].value(), std::sin(0.5));
  EXPECT_EQ(entries[1].row(), 0);
  EXPECT_EQ(entries[1].col(), 1);
}

// From (row, col, value) entries: order does not matter, a repeated entry adds (as Eigen's
// triplets do), an entry outside the matrix is rejected.
TEST(CompiledMatrix, BuildsFromEntries) {
  GiNaC::symbol x("x"), y("y");
  const CompiledMatrix c(2, 2, {{1, 1, x * y}, {0, 0, x}, {1, 1, 1}, {0, 1, 0}}, {x, y});
  EXPECT_EQ(c.nonzeros(), 3u);
  double out[4];
  const double at[2] = {2.0, 3.0};
  c.evaluate(at, out);
  EXPECT_DOUBLE_EQ(out[0], 2.0);
  EXPECT_DOUBLE_EQ(out[1], 0.0);
  EXPECT_DOUBLE_EQ(out[2], 0.0);
  EXPECT_DOUBLE_EQ(out[3], 7.0);
  EXPECT_THROW(CompiledMatrix(2, 2, {{2, 0, x}}, {x}), std::invalid_argument);
}

}  // namespace
}  // namespace pcdgen
