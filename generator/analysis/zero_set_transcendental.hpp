#pragma once
// Components of a singular set whose ring has a coordinate both inside and outside sin/cos
// (RingVariable::mixed: θ, S, C independent with S² + C² = 1, a relaxation whose zero set contains
// the true one, so an empty relaxed set proves the true one empty). A relaxed component is the
// true set's component translated back in one of three ways:
//   - its generators do not involve θ itself: θ is then free in it, and the component in the
//     spec's terms is the one given by S, C alone (exact; analysis/zero_set.cpp finishes it as an
//     algebraic one, one dimension less per such θ);
//   - its generators involve only θ, sin θ, cos θ of one coordinate (the others free): the real
//     roots in θ's bounds are isolated by interval Newton (analysis/transcendental_roots.hpp) and
//     reported as points only when each is certified to be exactly one root, the rest as
//     undecided boxes. Finitely many relaxed points are algebraic, and sin θ = S with θ algebraic
//     and nonzero is impossible (Lindemann–Weierstrass): only θ = 0 can be one, decided exactly.
//     On a relaxed curve with several equations, a root of the shortest one is a point of the
//     curve where the other minimal primes of (that equation, S² + C² − 1) are excluded;
//   - anything else: kept with its exact equations, its real points "not decided".
#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

#include "analysis/zero_set_problem.hpp"

namespace pcdgen::zero_set_detail {

enum class MixedCase { algebraic, univariate, other };

// Which case the component's generators are; for `univariate`, `plain` is the index (into
// p.variables) of the θ that is involved.
MixedCase mixed_case(const Prepared& p, const std::vector<GiNaC::ex>& generators, std::size_t& plain);

// The number of mixed coordinates of the ring: a relaxed component has this many dimensions more
// than the true one where it does not involve them.
int mixed_coordinates(const Prepared& p);

// The `univariate` case (θ = p.variables[plain]); nullopt, with a note, when it provably has no
// real point. `branches`, when given, are the other minimal primes of (the component's shortest
// equation, S² + C² − 1): a root of that equation where all of them are excluded lies on the
// component (the certificate for components with several equations).
std::optional<ZeroSetComponent> univariate_component(const Prepared& p, const std::vector<GiNaC::ex>& generators,
                                                     int relaxed_dimension, std::size_t plain,
                                                     const std::vector<std::vector<GiNaC::ex>>* branches,
                                                     std::string& note);

// The shortest equation of a `univariate` component that is not S² + C² − 1 (the one solved), and
// whether the component needs `branches` (it has several equations and is a curve of the
// relaxation).
GiNaC::ex solved_equation(const Prepared& p, const std::vector<GiNaC::ex>& generators);
bool needs_branches(const Prepared& p, const std::vector<GiNaC::ex>& generators, int relaxed_dimension,
                    std::size_t plain);

// The `other` case: the exact equations, nothing claimed about real points.
ZeroSetComponent undecided_component(const Prepared& p, const std::vector<GiNaC::ex>& generators,
                                     int relaxed_dimension);

}  // namespace pcdgen::zero_set_detail
