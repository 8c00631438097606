#pragma once
// Two sound tests about real points of polynomial systems, used to drop complex-only components
// of a singular set: interval evaluation of a polynomial over a box (outward rounded, so an
// interval that excludes 0 proves the polynomial has no zero there), and the exact number of
// distinct real roots of a univariate polynomial over ℚ (Sturm's theorem).
#include <ginac/ginac.h>

#include <map>

namespace pcdgen {

struct Interval {
  double lo, hi;
  bool contains_zero() const { return lo <= 0 && hi >= 0; }
};

// `e` polynomial in the box's symbols with rational coefficients; throws std::invalid_argument
// for anything else. Infinite bounds are allowed.
Interval interval_of(const GiNaC::ex& e, const std::map<GiNaC::ex, Interval, GiNaC::ex_is_less>& box);

// Distinct real roots of a nonzero polynomial in `x` with rational coefficients.
int real_root_count(const GiNaC::ex& p, const GiNaC::symbol& x);

}  // namespace pcdgen
