#pragma once
// Lemma 1: β = 0 iff M2ᵀDs = 0. Both sides are decided on their own by exact zero tests (proved
// zero, refuted by a witness, or not decided), and the numeric check of β from eq. (7) at the
// sample points (lemma1_numeric) is kept as the claim's numeric half.
#include <ginac/ginac.h>

#include <vector>

#include "analysis/block_decomposition.hpp"
#include "analysis/decomposition.hpp"

namespace pcdgen {

// Sets d.beta_verdict, d.beta_nonzero, d.beta_undecided, d.beta_at_parameter_values and d.lemma1.
// `exact` (under --normalize): the blocks on the exact basis, where a side proved zero carries over.
void decide_lemma1(const Model& model, Decomposition& d, const BlockWork* exact, const Claim& lemma1_numeric,
                   const std::vector<GiNaC::exmap>& points);

}  // namespace pcdgen
