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

constexpr double two_pi = 6.283185307179586476925286766559;

// The 2π-equivalent of `target` nearest to `current` (angles are compared modulo 2π).
inline double nearest_equivalent(double target, double current) {
  return target + two_pi * std::round((current - target) / two_pi);
}

inline double wrapped_difference(double a, double b) { return a - nearest_equivalent(b, a); }

// The nonzero entries (row, column) of a generated matrix, known exactly at generation. Products
// through a pattern skip the structural zeros (a formation's S is 12×8 with 16 nonzeros); the
// sums keep the dense order, so results are those of the dense product.
struct Entry {
  int row, col;
};

// The pattern is a template argument, so the products unroll into straight-line code with
// constant indices. Matrices more than half full keep Eigen's vectorised dense product.
template <class A, std::size_t K>
constexpr bool use_pattern = 2 * K <= static_cast<std::size_t>(A::SizeAtCompileTime);

template <const auto& Pattern, class A, class X, class Y>
void pattern_times(const A& a, const X& x, Y&& y) noexcept {
  if constexpr (use_pattern<A, Pattern.size()>) {
    y.setZero();
    const auto accumulate = [&]<std::size_t... k>(std::index_sequence<k...>) {
      ((y(Pattern[k].row) += a(Pattern[k].row, Pattern[k].col) * x(Pattern[k].col)), ...);
    };
    accumulate(std::make_index_sequence<Pattern.size()>{});
  } else {
    y.noalias() = a.lazyProduct(x);
  }
}

template <const auto& Pattern, class A, class X, class Y>
void pattern_transpose_times(const A& a, const X& x, Y&& y) noexcept {
  if constexpr (use_pattern<A, Pattern.size()>) {
    y.setZero();
    const auto accumulate = [&]<std::size_t... k>(std::index_sequence<k...>) {
      ((y(Pattern[k].col) += a(Pattern[k].row, Pattern[k].col) * x(Pattern[k].row)), ...);
    };
    accumulate(std::make_index_sequence<Pattern.size()>{});
  } else {
    y.noalias() = a.transpose().lazyProduct(x);
  }
}

// The Frobenius norm of a matrix that is zero outside its pattern.
template <const auto& Pattern, class A>
double pattern_norm(const A& a) noexcept {
  if constexpr (use_pattern<A, Pattern.size()>) {
    double sum = 0;
    for (const Entry& e : Pattern) sum += a(e.row, e.col) * a(e.row, e.col);
    return std::sqrt(sum);
  } else {
    return a.norm();
  }
}

}  // namespace pcdgen
