#pragma once
// A canonical form of rational functions of symbols and sin/cos, modulo sin² + cos² = 1 and the
// angle-addition identities, for the tests "does this entry depend on θ?" and for printing an
// entry that is a constant in disguise as that constant.
//
// The form: sin/cos (and tan) of sums, differences, negated and integer multiples of atoms are
// expanded into sin/cos of the atoms (symbolic/simplify.hpp, expand_trig); each pair (sin a, cos a)
// becomes (S, C); the denominator is cleared of every S by multiplying with its conjugate
// (a + bS)(a − bS) = a² − b²(1 − C²); every S² is replaced by 1 − C² (angles in the order of their
// canonical text). Over the field of fractions of the circle's coordinate ring, an element is
// uniquely Σ α_J S^J with J a set of angles and α_J rational in the C's and the other symbols, so
// two expressions equal as functions get the same form (up to the sign and normal form of the
// fraction, which canonical_order fixes when printing). In particular an entry that does not depend
// on θ has a form without θ, and a constant one is that constant.
//
// Every form returned has been proved equal to its input by the exact zero test (simplify.hpp).
#include <ginac/ginac.h>

#include <optional>

namespace pcdgen {

// The canonical form of e, or nullopt when e is outside the class (other functions of the angles,
// a denominator that vanishes identically), too large (over `max_size` characters of canonical
// text: the conjugates square the denominator), or when the proof of equality did not succeed.
std::optional<GiNaC::ex> trig_canonical(const GiNaC::ex& e, std::size_t max_size = 20000);

// e in a form without the symbol x when it provably does not depend on x (e itself when it has no
// x; otherwise its canonical form, when that has none), else nullopt.
std::optional<GiNaC::ex> free_of(const GiNaC::ex& e, const GiNaC::ex& x);

// Whether e may depend on the symbol x: false only when e provably does not (its canonical form
// has no x, or e has no x at all). Without a canonical form the answer is true, the conservative
// side for every caller (a rejected spec, a merged block, a parameter named as entering).
bool may_depend_on(const GiNaC::ex& e, const GiNaC::ex& x);

// True when e has sin, cos or tan of something other than a symbol (θ1 − θ2, 2θ, −θ, ψ + θ): the
// expressions whose printed form the angle-addition identities may shorten.
bool has_compound_trig(const GiNaC::ex& e);

}  // namespace pcdgen
