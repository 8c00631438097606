// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The pcdgen runtime: a small header library that generated systems compile against. It never
// includes GiNaC; everything here works on fixed-size Eigen types and allocates nothing in the
// step functions (dynamics, control, integration, supervision).
#include "pcdgen/version.hpp"

// Large stacked systems (e.g. 64 robots, n = 192) use fixed-size matrices above Eigen's default
// 128 KiB stack-object limit; they are still allocation-free, so lift the compile-time check.
#ifndef EIGEN_STACK_ALLOCATION_LIMIT
#define EIGEN_STACK_ALLOCATION_LIMIT 0
#endif

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace pcdgen {

template <int R>
using Vec = Eigen::Matrix<double, R, 1>;
template <int R, int C>
using Mat = Eigen::Matrix<double, R, C>;

// Step-function status flags (bitwise): never a silent NaN.
enum Status : unsigned {
  status_ok = 0u,
  status_singular_inertia = 1u,     // Hs or Hr (nearly) singular: near a degenerate set of M
  status_singular_allocation = 2u,  // SᵀB (nearly) rank deficient: inputs cannot realise (us, ur)
  status_non_finite = 4u,           // a NaN or infinity appeared
  status_diverged = 8u,             // the state left the simulation's divergence bound
  status_constraint_drift = 16u,    // ‖As ṡ‖ beyond the simulation's tolerance
};

inline const char* status_text(unsigned s) {
  if (s == status_ok) return "ok";
  if (s & status_non_finite) return "non-finite value";
  if (s & status_singular_inertia) return "singular inertia (near a degenerate configuration)";
  if (s & status_diverged) return "divergence (the state left the bound)";
  if (s & status_constraint_drift) return "constraint drift (‖As ṡ‖ beyond the tolerance)";
  return "singular actuator allocation";
}

// Whether every entry of x is finite: Σ 0·x_i is 0 for finite entries and NaN once one is infinite
// or NaN. One vectorised pass without a branch per entry, where Eigen's allFinite() tests x − x
// entry by entry (3 % of a closed-loop sample of 4 robots, perf). Vectors of one or two entries,
// which leave the sum nothing to vectorise, and dynamic ones are tested entry by entry.
template <class Derived>
[[gnu::always_inline]] inline bool all_finite(const Eigen::MatrixBase<Derived>& x) noexcept {
  constexpr int size = Derived::SizeAtCompileTime;
  if constexpr (size == 0) {
    return true;
  } else if constexpr (size <= 2) {
    bool finite = true;
    for (Eigen::Index i = 0; i < x.size(); ++i) finite = finite & std::isfinite(x(i));
    return finite;
  } else {
    return (x.array() * 0.0).sum() == 0.0;
  }
}

constexpr double two_pi = 6.283185307179586476925286766559;

// The 2π-equivalent of `target` nearest to `current` (angles are compared modulo 2π).
inline double nearest_equivalent(double target, double current) {
  return target + two_pi * std::round((current - target) / two_pi);
}

inline double wrapped_difference(double a, double b) { return a - nearest_equivalent(b, a); }

// The nonzero entries (row, column) of a generated matrix, known exactly at generation (row-major).
struct Entry {
  int row, col;
};

// An R × C matrix stored by its pattern's entries alone: values[k] is entry (Pattern[k].row,
// Pattern[k].col), every other entry is zero for every state. The generated functions write
// values[k] directly, so an evaluation touches as many doubles as there are nonzeros, stored
// contiguously; a dense fixed-size S of 256 robots (768 × 512, 3 MB, 768 nonzeros) cost a cache
// miss per entry. Zero from construction.
template <int R, int C, const auto& Pattern>
struct PatternMatrix {
  static constexpr int rows = R, cols = C;
  std::array<double, Pattern.size()> values{};

  // The position of (i, j) in the pattern, or -1 for a structural zero.
  static constexpr int index(int i, int j) noexcept {
    for (std::size_t k = 0; k < Pattern.size(); ++k)
      if (Pattern[k].row == i && Pattern[k].col == j) return static_cast<int>(k);
    return -1;
  }
  // Entry (i, j), by a search of the pattern: for checks and tests, not for step functions.
  double operator()(int i, int j) const noexcept {
    const int k = index(i, j);
    return k < 0 ? 0.0 : values[static_cast<std::size_t>(k)];
  }
  Mat<R, C> dense() const noexcept {
    Mat<R, C> m = Mat<R, C>::Zero();
    for (std::size_t k = 0; k < Pattern.size(); ++k) m(Pattern[k].row, Pattern[k].col) = values[k];
    return m;
  }
  double norm() const noexcept {  // Frobenius
    double sum = 0;
    for (double v : values) sum += v * v;
    return std::sqrt(sum);
  }
};

// Small patterns unroll into straight-line code with constant indices; large ones (a formation of
// many robots) are a loop over the pattern, which compiles in time linear in it. The sums run in
// the dense product's order.
inline constexpr std::size_t unrolled_pattern_limit = 64;

// Where each row's entries start in a row-major pattern (entry k of row i: starts[i] <= k <
// starts[i + 1]), for the loops below: a row's sum stays in a register, not in y.
template <int R, const auto& Pattern>
inline constexpr std::array<std::size_t, R + 1> pattern_row_starts = [] {
  std::array<std::size_t, R + 1> starts{};
  for (std::size_t k = 0; k < Pattern.size(); ++k) ++starts[static_cast<std::size_t>(Pattern[k].row) + 1];
  for (std::size_t i = 0; i < static_cast<std::size_t>(R); ++i) starts[i + 1] += starts[i];
  return starts;
}();

// The number of entries of every row when all R rows have the same (a stacked system's S, B, SᵀB,
// Qsr: one or two per row), else 0: the loops below then run a row's entries as straight-line code.
template <int R, const auto& Pattern>
inline constexpr std::size_t uniform_row_length = [] {
  constexpr auto& starts = pattern_row_starts<R, Pattern>;
  for (std::size_t i = 1; i <= static_cast<std::size_t>(R); ++i)
    if (starts[i] - starts[i - 1] != starts[1]) return std::size_t{0};
  return starts[1];
}();

// sum + Σ Sign·a_k x_col(k) over row i's entries, in their order.
template <int Sign, int R, const auto& Pattern, std::size_t Length, class Values, class X>
double row_sum(const Values& values, const X& x, int i, double sum) noexcept {
  if constexpr (Length > 0) {
    const std::size_t first = static_cast<std::size_t>(i) * Length;
    [&]<std::size_t... j>(std::index_sequence<j...>) {
      ((sum += Sign * values[first + j] * x(Pattern[first + j].col)), ...);
    }
    (std::make_index_sequence<Length>{});
  } else {
    constexpr auto& starts = pattern_row_starts<R, Pattern>;
    const auto row = static_cast<std::size_t>(i);
    for (std::size_t k = starts[row]; k < starts[row + 1]; ++k) sum += Sign * values[k] * x(Pattern[k].col);
  }
  return sum;
}

// A pattern's entries column by column (entries[starts[j]] … entries[starts[j + 1] − 1] are
// column j's, in the pattern's order), for the loop of Aᵀx.
template <std::size_t Columns, std::size_t Entries>
struct ColumnOrder {
  std::array<std::size_t, Columns + 1> starts{};
  std::array<std::size_t, Entries> entries{};
};

template <int C, const auto& Pattern>
inline constexpr ColumnOrder<C, Pattern.size()> pattern_column_order = [] {
  ColumnOrder<C, Pattern.size()> order;
  for (std::size_t k = 0; k < Pattern.size(); ++k) ++order.starts[static_cast<std::size_t>(Pattern[k].col) + 1];
  for (std::size_t j = 0; j < static_cast<std::size_t>(C); ++j) order.starts[j + 1] += order.starts[j];
  std::array<std::size_t, C + 1> next = order.starts;
  for (std::size_t k = 0; k < Pattern.size(); ++k) order.entries[next[static_cast<std::size_t>(Pattern[k].col)]++] = k;
  return order;
}();

// The sums of one row (or one column) of a small pattern as straight-line code with constant
// indices, in a register: stores into y between the additions of one row cost a store-to-load
// forward each (a 12 × 8 B times u took 13 ns at N = 4).
template <int Sign, int R, const auto& Pattern, std::size_t Row, class Values, class X>
double unrolled_row_sum(const Values& values, const X& x, double sum) noexcept {
  constexpr auto& starts = pattern_row_starts<R, Pattern>;
  constexpr std::size_t first = starts[Row];
  [&]<std::size_t... j>(std::index_sequence<j...>) {
    ((sum += Sign * values[first + j] * x(Pattern[first + j].col)), ...);
  }
  (std::make_index_sequence<starts[Row + 1] - first>{});
  return sum;
}

template <int C, const auto& Pattern, std::size_t Column, class Values, class X>
double unrolled_column_sum(const Values& values, const X& x) noexcept {
  constexpr auto& order = pattern_column_order<C, Pattern>;
  constexpr std::size_t first = order.starts[Column];
  double sum = 0;
  [&]<std::size_t... j>(std::index_sequence<j...>) {
    ((sum += values[order.entries[first + j]] * x(Pattern[order.entries[first + j]].row)), ...);
  }
  (std::make_index_sequence<order.starts[Column + 1] - first>{});
  return sum;
}

// Up to this many rows (columns), a small pattern's product is written row by row (column by
// column); beyond, entry by entry, so that a tall matrix with few entries does not unroll all
// its rows.
inline constexpr int unrolled_rows_limit = 128;

template <const auto& Pattern>
constexpr bool row_major() noexcept {
  for (std::size_t k = 1; k < Pattern.size(); ++k)
    if (Pattern[k].row < Pattern[k - 1].row ||
        (Pattern[k].row == Pattern[k - 1].row && Pattern[k].col <= Pattern[k - 1].col))
      return false;
  return true;
}

// y += Sign · A x (Sign = ±1): a term of a sum, without a temporary per product.
template <int Sign, int R, int C, const auto& Pattern, class X, class Y>
void pattern_times_add(const PatternMatrix<R, C, Pattern>& a, const X& x, Y&& y) noexcept {
  static_assert(Sign == 1 || Sign == -1);
  if constexpr (Pattern.size() <= unrolled_pattern_limit && R <= unrolled_rows_limit) {
    static_assert(row_major<Pattern>(), "the generator writes patterns row-major");
    constexpr auto& starts = pattern_row_starts<R, Pattern>;
    [&]<std::size_t... i>(std::index_sequence<i...>) {
      // Rows without entries keep y(i). The same order of additions as y(i) += ... entry by entry.
      ((starts[i] == starts[i + 1] ? void() : void(y(i) = unrolled_row_sum<Sign, R, Pattern, i>(a.values, x, y(i)))),
       ...);
    }
    (std::make_index_sequence<R>{});
  } else if constexpr (Pattern.size() <= unrolled_pattern_limit) {
    const auto accumulate = [&]<std::size_t... k>(std::index_sequence<k...>) {
      ((y(Pattern[k].row) += Sign * a.values[k] * x(Pattern[k].col)), ...);
    };
    accumulate(std::make_index_sequence<Pattern.size()>{});
  } else {
    static_assert(row_major<Pattern>(), "the generator writes patterns row-major");
    constexpr auto& starts = pattern_row_starts<R, Pattern>;
    constexpr std::size_t length = uniform_row_length<R, Pattern>;
    for (int i = 0; i < R; ++i) {
      const auto row = static_cast<std::size_t>(i);
      if (length == 0 && starts[row] == starts[row + 1]) continue;
      // The same order of additions as y(i) += ... entry by entry.
      y(i) = row_sum<Sign, R, Pattern, length>(a.values, x, i, y(i));
    }
  }
}

// y = A x.
template <int R, int C, const auto& Pattern, class X, class Y>
void pattern_times(const PatternMatrix<R, C, Pattern>& a, const X& x, Y&& y) noexcept {
  if constexpr (Pattern.size() <= unrolled_pattern_limit && R <= unrolled_rows_limit) {
    static_assert(row_major<Pattern>(), "the generator writes patterns row-major");
    [&]<std::size_t... i>(std::index_sequence<i...>) {
      ((y(i) = unrolled_row_sum<1, R, Pattern, i>(a.values, x, 0.0)), ...);
    }
    (std::make_index_sequence<R>{});
  } else if constexpr (Pattern.size() <= unrolled_pattern_limit) {
    y.setZero();
    pattern_times_add<1>(a, x, y);
  } else {
    static_assert(row_major<Pattern>(), "the generator writes patterns row-major");
    for (int i = 0; i < R; ++i) y(i) = row_sum<1, R, Pattern, uniform_row_length<R, Pattern>>(a.values, x, i, 0.0);
  }
}

// y = Aᵀ x.
template <int R, int C, const auto& Pattern, class X, class Y>
void pattern_transpose_times(const PatternMatrix<R, C, Pattern>& a, const X& x, Y&& y) noexcept {
  if constexpr (Pattern.size() <= unrolled_pattern_limit && C <= unrolled_rows_limit) {
    [&]<std::size_t... j>(std::index_sequence<j...>) {
      ((y(j) = unrolled_column_sum<C, Pattern, j>(a.values, x)), ...);
    }
    (std::make_index_sequence<C>{});
  } else if constexpr (Pattern.size() <= unrolled_pattern_limit) {
    y.setZero();
    const auto accumulate = [&]<std::size_t... k>(std::index_sequence<k...>) {
      ((y(Pattern[k].col) += a.values[k] * x(Pattern[k].row)), ...);
    };
    accumulate(std::make_index_sequence<Pattern.size()>{});
  } else {
    // Column by column, each column's sum in a register, in the order of the entries (the same
    // additions as a pass over the pattern adding into y).
    constexpr auto& by_column = pattern_column_order<C, Pattern>;
    for (std::size_t j = 0; j < static_cast<std::size_t>(C); ++j) {
      double sum = 0;
      for (std::size_t e = by_column.starts[j]; e < by_column.starts[j + 1]; ++e) {
        const std::size_t k = by_column.entries[e];
        sum += a.values[k] * x(Pattern[k].row);
      }
      y(static_cast<int>(j)) = sum;
    }
  }
}

// sin q_i and cos q_i of a model's angles i = Model::angles[k], by k: what the generated stage
// bodies read instead of calling sin and cos (pcdgen/angles.hpp computes them).
template <int K>
struct AngleTrig {
  Vec<K> sin, cos;
};

// The checks of a generated diagonal_dynamics(), made as its body writes each output, so that no
// pass over the outputs follows: the smallest pivot and the largest |pivot| (at least 1) of Hs
// and of Hr, for the singularity test of pcdgen/dynamics.hpp, and whether every entry of q̇ and
// v̇ is finite. A NaN pivot becomes the smallest and stays so, and fails that test.
struct DiagonalDynamicsCheck {
  double hs_smallest = std::numeric_limits<double>::infinity(), hs_largest = 1;
  double hr_smallest = std::numeric_limits<double>::infinity(), hr_largest = 1;
  bool dq_finite = true, dv_finite = true;

  static void scan(double p, double& smallest, double& largest) noexcept {
    smallest = ((p < smallest) | (p != p)) ? p : smallest;  // `|`, not `||`: no branch
    largest = std::abs(p) > largest ? std::abs(p) : largest;
  }
  void pivot_s(double p) noexcept { scan(p, hs_smallest, hs_largest); }
  void pivot_r(double p) noexcept { scan(p, hr_smallest, hr_largest); }
  void dq(double x) noexcept { dq_finite = dq_finite & std::isfinite(x); }
  void dv(double x) noexcept { dv_finite = dv_finite & std::isfinite(x); }
};

}  // namespace pcdgen
