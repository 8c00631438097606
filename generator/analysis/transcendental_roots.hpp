#pragma once
// Certified real roots of f(θ) = p(θ, sin θ, cos θ) on a closed interval, p a polynomial over ℚ:
// the singular sets of entries where a coordinate appears both inside and outside sin/cos
// (analysis/zero_set.hpp treats θ, sin θ, cos θ as independent ring variables, a relaxation, and
// comes here for the components that involve θ itself).
//
// The method is interval Newton with bisection, in outward-rounded interval arithmetic (every
// operation rounded to nearest and then widened by one ulp each way, which contains the exact
// result), with enclosures of sin and cos on intervals from their values at the ends (widened by
// two ulps: glibc's sin and cos are within one) and their extrema inside. On a box X with midpoint
// m and f'(X) ∌ 0, N = m − f(m)/f'(X) contains every root in X; N ⊂ interior(X) proves exactly one
// (Brouwer plus monotonicity), N ∩ X = ∅ proves none, and so does 0 ∉ f(X). What is neither
// resolved nor excluded when the boxes reach the width limit (a multiple root, a root on the
// interval's end) is returned as undecided, never as a root.
//
// θ = 0 is decided exactly as well: f(0) = p(0, 0, 1) is a rational number.
#include <ginac/ginac.h>

#include <vector>

namespace pcdgen {

struct RootBox {
  double lo = 0, hi = 0;
};

struct TranscendentalRoots {
  std::vector<RootBox> roots;      // each holds exactly one root of f (certified), in increasing order
  bool zero_is_root = false;       // f(0) = 0 exactly (then one of `roots`, or of `undecided`, holds 0)
  std::vector<RootBox> undecided;  // may hold roots: not resolved, merged where they touch
};

// The roots of p(x, sin x, cos x) in [lo, hi] (finite, lo ≤ hi). `p` polynomial in x, S, C with
// rational coefficients; throws std::invalid_argument otherwise.
TranscendentalRoots isolate_roots(const GiNaC::ex& p, const GiNaC::symbol& x, const GiNaC::symbol& S,
                                  const GiNaC::symbol& C, double lo, double hi);

// True when p(x, sin x, cos x) provably has no zero in [lo, hi] (outward-rounded enclosure,
// bisected up to `depth` times).
bool no_zero_in(const GiNaC::ex& p, const GiNaC::symbol& x, const GiNaC::symbol& S, const GiNaC::symbol& C, double lo,
                double hi, int depth = 12);

}  // namespace pcdgen
