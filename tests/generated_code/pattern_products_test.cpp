// The runtime's products by a matrix stored by its pattern (runtime/pcdgen/runtime.hpp): A x,
// y ± A x and Aᵀ x, for patterns small enough to unroll and for large ones (uniform rows, rows
// of different lengths, empty rows and columns). Each is compared with the sum taken entry by
// entry in the pattern's order (the same additions, so equal to the last bit) and with Eigen's
// dense product.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "pcdgen/runtime.hpp"

namespace {

using pcdgen::Entry;
using pcdgen::PatternMatrix;
using pcdgen::Vec;

constexpr int R = 60, C = 40;

// Two entries in every row (uniform length): (i, i mod C) and (i, (7 i + 3) mod C), sorted.
constexpr std::array<Entry, 2 * R> uniform_rows = [] {
  std::array<Entry, 2 * R> p{};
  for (int i = 0; i < R; ++i) {
    const int a = i % C, b = (7 * i + 3) % C == a ? (a + 1) % C : (7 * i + 3) % C;
    p[2 * i] = {i, a < b ? a : b};
    p[2 * i + 1] = {i, a < b ? b : a};
  }
  return p;
}();

// Rows of 0 to 3 entries (row i has i mod 4), columns 5 … 34 only: empty rows and empty columns.
constexpr std::size_t ragged_size = [] {
  std::size_t n = 0;
  for (int i = 0; i < R; ++i) n += static_cast<std::size_t>(i % 4);
  return n;
}();
constexpr std::array<Entry, ragged_size> ragged_rows = [] {
  std::array<Entry, ragged_size> p{};
  std::size_t k = 0;
  for (int i = 0; i < R; ++i) {
    const std::size_t first = k;
    for (int j = 0; j < i % 4; ++j) p[k++] = {i, 5 + (i + 10 * j) % 30};
    for (std::size_t a = first + 1; a < k; ++a)  // row-major: the row's columns in order
      for (std::size_t b = a; b > first && p[b - 1].col > p[b].col; --b) std::swap(p[b - 1], p[b]);
  }
  return p;
}();

// A small pattern (unrolled): a 3 × 3 lower triangle.
constexpr std::array<Entry, 6> small = {{{0, 0}, {1, 0}, {1, 1}, {2, 0}, {2, 1}, {2, 2}}};

template <int Rows, int Cols, const auto& Pattern>
struct Case {
  PatternMatrix<Rows, Cols, Pattern> a;
  Vec<Cols> x;
  Vec<Rows> y;
  Case() {
    for (std::size_t k = 0; k < Pattern.size(); ++k) a.values[k] = std::sin(1.0 + 0.37 * static_cast<double>(k));
    for (int j = 0; j < Cols; ++j) x(j) = std::cos(2.0 + 0.51 * j);
    for (int i = 0; i < Rows; ++i) y(i) = std::sin(0.3 * i);
  }
  // A x + Sign · … entry by entry, in the pattern's order, starting from `start`.
  template <int Sign>
  Vec<Rows> by_entries(const Vec<Rows>& start) const {
    Vec<Rows> out = start;
    for (std::size_t k = 0; k < Pattern.size(); ++k) out(Pattern[k].row) += Sign * a.values[k] * x(Pattern[k].col);
    return out;
  }
  Vec<Cols> transpose_by_entries(const Vec<Rows>& z) const {
    Vec<Cols> out = Vec<Cols>::Zero();
    for (std::size_t k = 0; k < Pattern.size(); ++k) out(Pattern[k].col) += a.values[k] * z(Pattern[k].row);
    return out;
  }
};

template <int Rows, int Cols, const auto& Pattern>
void check_products() {
  const Case<Rows, Cols, Pattern> c;
  Vec<Rows> product;
  pcdgen::pattern_times(c.a, c.x, product);
  EXPECT_EQ(product, c.template by_entries<1>(Vec<Rows>::Zero()));
  EXPECT_LT((product - c.a.dense() * c.x).cwiseAbs().maxCoeff(), 1e-14);

  Vec<Rows> plus = c.y, minus = c.y;
  pcdgen::pattern_times_add<1>(c.a, c.x, plus);
  pcdgen::pattern_times_add<-1>(c.a, c.x, minus);
  EXPECT_EQ(plus, c.template by_entries<1>(c.y));
  EXPECT_EQ(minus, c.template by_entries<-1>(c.y));

  Vec<Cols> transposed = Vec<Cols>::Constant(99.0);  // every entry is written, the empty columns too
  pcdgen::pattern_transpose_times(c.a, c.y, transposed);
  EXPECT_EQ(transposed, c.transpose_by_entries(c.y));
  EXPECT_LT((transposed - c.a.dense().transpose() * c.y).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(PatternProducts, LargePatternWithUniformRows) {
  static_assert(pcdgen::uniform_row_length<R, uniform_rows> == 2);
  check_products<R, C, uniform_rows>();
}

TEST(PatternProducts, LargePatternWithRaggedAndEmptyRows) {
  static_assert(ragged_rows.size() > pcdgen::unrolled_pattern_limit);
  static_assert(pcdgen::uniform_row_length<R, ragged_rows> == 0);
  check_products<R, C, ragged_rows>();
}

TEST(PatternProducts, SmallPatternUnrolled) { check_products<3, 3, small>(); }

// pcdgen::all_finite, the step functions' test of their outputs, against std::isfinite entry by
// entry: one infinity or NaN at any position of any size, the largest finite values (whose sum
// would overflow, 0·x does not), and signed zeros.
template <int N>
void check_all_finite() {
  Vec<N> x;
  for (int i = 0; i < N; ++i) x(i) = (i % 2 ? -1 : 1) * std::numeric_limits<double>::max();
  EXPECT_TRUE(pcdgen::all_finite(x));
  x.setConstant(-0.0);
  EXPECT_TRUE(pcdgen::all_finite(x));
  for (double bad : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::quiet_NaN()})
    for (int at = 0; at < N; ++at) {
      for (int i = 0; i < N; ++i) x(i) = std::sin(1.0 + i) * 1e300;
      x(at) = bad;
      EXPECT_FALSE(pcdgen::all_finite(x)) << "size " << N << ", entry " << at << " = " << bad;
      EXPECT_FALSE(pcdgen::all_finite(x.template head<N>()));
    }
}

TEST(AllFinite, AgreesWithIsfiniteAtEverySize) {
  check_all_finite<1>();
  check_all_finite<3>();
  check_all_finite<8>();
  check_all_finite<12>();
  check_all_finite<192>();
}

}  // namespace
