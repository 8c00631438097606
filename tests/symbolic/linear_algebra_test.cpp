// exam_/check_: exact rank, dependent rows and null spaces.
#include "symbolic/linear_algebra.hpp"

#include <gtest/gtest.h>

#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::matrix;

TEST(NullSpace, VerticalCoinGivesThePapersBasis) {
  GiNaC::symbol th("theta"), rho("rho");
  matrix A = {{1, 0, -rho * GiNaC::cos(th)}, {0, 1, -rho * GiNaC::sin(th)}};
  const matrix D = null_space(A);
  ASSERT_EQ(D.cols(), 1u);
  EXPECT_TRUE(is_zero_exactly(D(0, 0) - rho * GiNaC::cos(th)));
  EXPECT_TRUE(is_zero_exactly(D(1, 0) - rho * GiNaC::sin(th)));
  EXPECT_TRUE(is_zero_exactly(D(2, 0) - 1));
}

TEST(NullSpace, AnnihilatesAndHasFullRankForARandomishMatrix) {
  GiNaC::symbol a("a"), b("b"), t("t");
  matrix A = {{a, 1, GiNaC::sin(t), 0}, {0, b, 1, GiNaC::cos(t)}};
  const matrix D = null_space(A);
  ASSERT_EQ(D.cols(), 2u);
  EXPECT_TRUE(is_zero_matrix(A.mul(D)));
  EXPECT_TRUE(row_reduce(D.transpose()).dependent_rows.empty());
}

TEST(RowReduce, FindsTheDependentRow) {
  GiNaC::symbol t("t");
  matrix A = {{GiNaC::cos(t), GiNaC::sin(t), 0}, {0, 0, 1}, {2 * GiNaC::cos(t), 2 * GiNaC::sin(t), 3}};
  const RowReduction rr = row_reduce(A);
  EXPECT_EQ(rr.pivot_columns.size(), 2u);
  ASSERT_EQ(rr.dependent_rows.size(), 1u);
}

TEST(RowReduce, TrigIdentityMakesRowsDependent) {
  GiNaC::symbol t("t");
  // Row 2 = (sin²+cos²)·row 1: dependent only by the Pythagorean identity.
  matrix A = {{1, GiNaC::sin(t)}, {GiNaC::pow(GiNaC::sin(t), 2) + GiNaC::pow(GiNaC::cos(t), 2), GiNaC::sin(t)}};
  EXPECT_EQ(row_reduce(A).dependent_rows.size(), 1u);
}

}  // namespace
}  // namespace pcdgen
