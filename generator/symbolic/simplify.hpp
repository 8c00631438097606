#pragma once
// Exact zero tests and simplification for the expressions of mechanics: rational functions of
// symbols, sin/cos of (sums and integer multiples of) atoms, and other functions as opaque atoms.
//
// The zero test is a decision procedure for that class: trig functions are expanded to sin/cos
// of atomic angles, each pair (sin a, cos a) becomes (S, C), the rational function is brought to
// normal form, and its numerator is reduced modulo S^2 + C^2 - 1 to a + b*S with a, b free of S;
// the numerator vanishes identically iff a and b expand to zero. Nothing is decided by "looks zero".
//
// Square roots (from an orthonormalised basis) are algebraic atoms: each sqrt(g) becomes a symbol
// R with R^2 = g adjoined, and the numerator is reduced modulo R^2 - g as well. A numerator that
// reduces to zero is zero whatever the roots are, so "zero" stays a proof; a nonzero remainder is
// not a proof of nonzero (the roots may satisfy further relations, sqrt(x)sqrt(y) = sqrt(xy)).
#include <ginac/ginac.h>

#include <string>

namespace pcdgen {

// The three outcomes of the exact zero test. `nonzero` means the normal form's numerator is a
// nonzero polynomial in a class where that decides it (rational in symbols and in sin/cos of
// symbols, no other atoms): the expression is not identically zero as a function.
enum class ZeroVerdict { zero, nonzero, undecided };

struct ZeroTest {
  ZeroVerdict verdict = ZeroVerdict::undecided;
  std::string reason;  // for `undecided`: the step that could not decide, naming the atom
};

ZeroTest zero_test(const GiNaC::ex& e);

// True only when e is provably zero (zero_test(e).verdict == zero): "nonzero" and "could not
// decide" are both false, so callers that need a proof of nonzero must use zero_test.
bool is_zero_exactly(const GiNaC::ex& e);

// A canonical, compact form for display and further work: normal form with trig identities
// applied where they shorten the result. Equal to e as a function.
GiNaC::ex simplify(const GiNaC::ex& e);

// sin/cos/tan of sums and integer multiples rewritten in terms of sin/cos of atomic angles.
GiNaC::ex expand_trig(const GiNaC::ex& e);

// The length of the canonical text (a size measure for choosing between forms and pivots). Not
// GiNaC's node count: that differs between (m-d)^2 and -(d-m)^2-style variants, which GiNaC
// picks by hash order, so choices made by it would change from run to run.
std::size_t expression_size(const GiNaC::ex& e);

}  // namespace pcdgen
