#pragma once
// Two sound tests about real points of polynomial systems, used to drop complex-only components
// of a singular set: interval evaluation of a polynomial over a box (symbolic/interval.hpp:
// outward rounded, so an interval that excludes 0 proves the polynomial has no zero there), and
// the exact number of distinct real roots of a univariate polynomial over ℚ (Sturm's theorem).
#include <ginac/ginac.h>

#include "symbolic/interval.hpp"

namespace pcdgen {

// Distinct real roots of a nonzero polynomial in `x` with rational coefficients.
int real_root_count(const GiNaC::ex& p, const GiNaC::symbol& x);

}  // namespace pcdgen
