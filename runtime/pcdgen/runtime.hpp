#pragma once
// The pcdgen runtime: a small header library that generated systems compile against. It never
// includes GiNaC; everything here works on fixed-size Eigen types and allocates nothing in the
// step functions (dynamics, control, integration, supervision).
#define PCDGEN_RUNTIME_VERSION 2

// Large stacked systems (e.g. 64 robots, n = 192) use fixed-size matrices above Eigen's default
// 128 KiB stack-object limit; they are still allocation-free, so lift the compile-time check.
#ifndef EIGEN_STACK_ALLOCATION_LIMIT
#define EIGEN_STACK_ALLOCATION_LIMIT 0
#endif

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>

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
};

inline const char* status_text(unsigned s) {
  if (s == status_ok) return "ok";
  if (s & status_non_finite) return "non-finite value";
  if (s & status_singular_inertia) return "singular inertia (near a degenerate configuration)";
  return "singular actuator allocation";
}

constexpr double two_pi = 6.283185307179586476925286766559;

// The 2π-equivalent of `target` nearest to `current` (angles are compared modulo 2π).
inline double nearest_equivalent(double target, double current) {
  return target + two_pi * std::round((current - target) / two_pi);
}

inline double wrapped_difference(double a, double b) { return a - nearest_equivalent(b, a); }

}  // namespace pcdgen
