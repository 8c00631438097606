#pragma once
// A rank-drop problem in ring form (analysis/zero_set.hpp): the spanning vectors as polynomial
// columns over ℚ in our own ring variables, denominators cleared, duplicates and zero vectors
// removed, and the cases decided without a Gröbner basis (a nonzero constant minor).
#include <ginac/ginac.h>

#include <memory>
#include <vector>

#include "analysis/trig_polynomial.hpp"
#include "analysis/zero_set.hpp"

namespace pcdgen::zero_set_detail {

struct Prepared {
  std::unique_ptr<TrigRing> ring;
  std::vector<std::vector<GiNaC::ex>> columns;  // polynomial, denominators cleared column by column
  std::vector<std::vector<GiNaC::ex>> exclude;  // polynomial, like columns
  std::vector<RingVariable> variables;
  unsigned dimension = 0, exclude_dimension = 0;
  int batch_index = -1;  // position in the Singular script, -1 when decided without it
  ZeroSet result;        // status and reason filled in when decided here
};

// Fills `p`; p.result.status is computed with a reason when decided, not computed/applicable
// when it cannot or need not be, and computed without a reason when Singular must decide.
void prepare(const Model& model, const RankDropProblem& problem, Prepared& p);

double binomial(unsigned n, unsigned k);

}  // namespace pcdgen::zero_set_detail
