#pragma once
// Exact zero tests and simplification for the expressions of mechanics: rational functions of
// symbols, sin/cos of (sums and integer multiples of) atoms, and other functions as opaque atoms.
//
// The zero test is a decision procedure for that class: trig functions are expanded to sin/cos
// of atomic angles, each pair (sin a, cos a) becomes (S, C), the rational function is brought to
// normal form, and its numerator is reduced modulo S^2 + C^2 - 1 to a + b*S with a, b free of S;
// the numerator vanishes identically iff a and b expand to zero. Nothing is decided by "looks zero".
#include <ginac/ginac.h>

namespace pcdgen {

bool is_zero_exactly(const GiNaC::ex& e);

// A canonical, compact form for display and further work: normal form with trig identities
// applied where they shorten the result. Equal to e as a function.
GiNaC::ex simplify(const GiNaC::ex& e);

// sin/cos/tan of sums and integer multiples rewritten in terms of sin/cos of atomic angles.
GiNaC::ex expand_trig(const GiNaC::ex& e);

// Number of nodes in the expression tree (a size measure for choosing between forms).
std::size_t expression_size(const GiNaC::ex& e);

}  // namespace pcdgen
