// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The minimum-norm least-squares solution x = A⁺b without factorising A: CGLS, conjugate gradients
// on AᵀA x = Aᵀb started at x = 0. Every iterate stays in range(Aᵀ), so the limit is the
// pseudo-inverse solution, as an SVD would give, for any A (over- or underdetermined, rank
// deficient, inconsistent b). A enters only through its products, so a caller passes pattern
// products (runtime.hpp) and one solve costs a few products per iteration, linear in A's
// nonzeros, where a fixed-size SVD of a formation's 2N × N matrices costs O(N³) per call and
// dominates the compile time of large systems.
//
// In exact arithmetic CGLS ends in at most rank(A) iterations; it stops once ‖Aᵀr‖ ≤ tolerance ×
// ‖Aᵀb‖. Directions with singular values below about tolerance × σ_max hardly move ‖Aᵀr‖, so they
// are left out, as the SVD's cutoff leaves them out. Allocation-free: fixed-size vectors only.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

namespace pcdgen {

struct LeastSquaresResult {
  int iterations = 0;
  bool converged = false;  // the tolerance was met within the iteration limit
};

// apply(x, y): y = A x (x in R^C, y in R^R); apply_transpose(y, x): x = Aᵀ y.
template <int R, int C, class Apply, class ApplyTranspose>
LeastSquaresResult min_norm_least_squares(const Apply& apply, const ApplyTranspose& apply_transpose, const Vec<R>& b,
                                          Vec<C>& x, double tolerance = 1e-12,
                                          int max_iterations = 2 * (R < C ? R : C) + 10) noexcept {
  LeastSquaresResult result;
  x.setZero();
  Vec<R> r = b, Ap;
  Vec<C> s, p;
  apply_transpose(r, s);
  p = s;
  double gamma = s.squaredNorm();
  const double stop = tolerance * tolerance * gamma;
  if (gamma == 0) {  // b ⟂ range(A): x = 0 is the answer
    result.converged = true;
    return result;
  }
  while (result.iterations < max_iterations) {
    ++result.iterations;
    apply(p, Ap);
    const double delta = Ap.squaredNorm();
    if (!(delta > 0)) break;
    const double alpha = gamma / delta;
    x += alpha * p;
    r -= alpha * Ap;
    apply_transpose(r, s);
    const double gamma_next = s.squaredNorm();
    if (gamma_next <= stop) {
      result.converged = true;
      break;
    }
    p = s + (gamma_next / gamma) * p;
    gamma = gamma_next;
  }
  return result;
}

}  // namespace pcdgen
