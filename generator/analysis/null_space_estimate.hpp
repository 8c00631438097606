#pragma once
// How large the null-space basis of a block's constraint rows, and what is computed from it, will
// be once multiplied out, estimated from the rows alone before any of it is computed.
//
// The basis is found by exact row reduction; each column of Ds is, up to a common factor, the
// vector of p×p minors of As (Cramer's rule), and choosing a basis valid everywhere expands the
// k×k minors of Ds and the sum of their squares (analysis/null_space_basis.cpp). A 1.2 kB spec of
// 3 rows on 5 coordinates with degree-4 entries in 4 shape coordinates gives a sum of squares of
// degree 48: GiNaC expanded it for the whole 600 s budget (5 GB after 35 s). What the analysis
// computes later (Hs, Q, Lemma 3's and Chow's minors, Singular's ideals) is built from the same
// entries, so the basis's size is the first thing to check.
//
// Each size is the smaller of two bounds on the expanded polynomial: the monomials of the degree
// reached in the variables the rows use, C(v + D, v), and the terms of its Leibniz expansion (for
// a p×p minor, the permanent of the entries' term counts). Cancellation only makes the result
// smaller; sparse rows (the paper's systems) stay far below either bound's worst case. A block
// whose largest size is beyond the `expanded-terms` limit (the limit of one expression of the
// spec) is refused with the estimate and the limit.
#include <string>

#include "analysis/blocks.hpp"
#include "model/model.hpp"

namespace pcdgen {

struct NullSpaceEstimate {
  double basis_terms = 0;    // an entry of Ds: a p×p minor of the rows
  double minor_terms = 0;    // a k×k minor of Ds
  double squares_terms = 0;  // the sum of the squares of Ds's maximal minors
  unsigned degree = 0;       // largest total degree of an entry of the rows (denominators cleared)
  unsigned variables = 0;    // variables of the rows: symbols and functions (sin θ, cos θ, ...)
  double largest() const;
  std::string what() const;  // which of the three is largest, in words
};

NullSpaceEstimate estimate_null_space(const Model& model, const Block& block);

}  // namespace pcdgen
