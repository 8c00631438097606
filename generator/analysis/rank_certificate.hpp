#pragma once
// A second, independent proof of a generic rank (Lemma 3, Chow): the spanning vectors evaluated
// *exactly* at a rational point, eliminated in exact rational arithmetic, and the nonzero maximal
// minor named. A minor that is nonzero at one point is not identically zero, so the generic rank
// is at least its size, whatever the symbolic zero test said. Angles are placed on rational points
// of the unit circle, cos θ = (1 − u²)/(1 + u²), sin θ = 2u/(1 + u²), so trigonometric fields
// stay rational; parameters take their exact values (the decimals the spec wrote).
#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "model/model.hpp"

namespace pcdgen {

struct RankCertificate {
  bool found = false;
  std::string reason;                   // why not, when not found
  unsigned claimed = 0;                 // the generic rank it was asked to certify
  unsigned rank = 0;                    // exact rank at the point (more than claimed would refute the claim)
  std::vector<unsigned> rows, vectors;  // the minor's coordinates and spanning vectors (0-based)
  std::string minor;                    // its exact value, e.g. "-24/25"
  std::string point;                    // e.g. "theta: (cos, sin) = (3/5, 4/5)"
  bool certifies() const { return found && rank == claimed; }
};

// `cols`: the spanning vectors (each of length `dimension`); `claimed`: the generic rank to certify.
RankCertificate certify_rank(const Model& model, const std::vector<std::vector<GiNaC::ex>>& cols, unsigned dimension,
                             unsigned claimed);

}  // namespace pcdgen
