#pragma once
// How many terms an expression has once multiplied out, estimated from its tree without expanding
// it: sums add, products multiply, p^n has at most C(m+n-1, n) monomials for a base of m terms,
// and sin/cos of Σ k_i a_i expand (as the exact zero tests do) into at most Π (|k_i| + 1) terms.
// An upper-bound flavoured estimate, saturating at 1e300; used to refuse a spec before an
// expansion that would take minutes or exhaust memory.
#include <ginac/ginac.h>

namespace pcdgen {

double estimated_expanded_terms(const GiNaC::ex& e);

}  // namespace pcdgen
