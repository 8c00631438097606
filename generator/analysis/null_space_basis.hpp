#pragma once
// The choice of Ds (Sec. III): a null-space basis of As(r) that is a basis wherever As has full
// row rank, whenever one exact elimination gives such a basis. Row reduction can pivot on an
// r-dependent coefficient although another column's is constant (As = [a, b, 1] pivoted on a
// gives a Ds that loses rank at a = 0, where As is regular); every later result would inherit it.
//
// Candidates are the pivot sets of As, the default (smallest pivots) first. A candidate's Ds is
// proved valid
//   everywhere  when a maximal minor of Ds, or the sum of squares of all of them, reduces to a
//               nonzero constant (Ds = [cos θ; sin θ] has sin² + cos² = 1), or
//   on the bounds  when interval arithmetic over the shape bounds keeps one such minor off zero;
// (the minors or their sum of squares kept off zero by interval arithmetic with every shape
// coordinate unbounded also prove "everywhere"); the first candidate proved everywhere is taken.
// When none is, k-column candidates built from the distinct pivot-basis columns and their sums
// and differences are judged the same way (at most 400), since every single elimination can
// degenerate where a combination does not. Else the first proved on the bounds, else the
// default, whose degeneracy set is then computed exactly (analysis/zero_set.hpp) and reported.
#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "analysis/blocks.hpp"
#include "model/model.hpp"

namespace pcdgen {

enum class BasisValidity { everywhere, on_bounds, not_proved };

struct BasisChoice {
  GiNaC::matrix Ds;
  std::vector<unsigned> pivots;  // block-local columns of As eliminated (empty for a combined basis)
  BasisValidity validity = BasisValidity::not_proved;
  std::string reason;  // the proof ("the minor on rows (x, y) is 1"), or what was tried
};

// `A`: the block's rows of As on the block's s (full row rank, at least one row).
BasisChoice choose_null_space(const GiNaC::matrix& A, const Model& model, const Block& block);

const char* validity_text(BasisValidity v);  // "everywhere" | "on the bounds" | "not proved"

}  // namespace pcdgen
