#pragma once
// Kinematic controllability (Sec. IV-C): Lemma 3's rank of D̄s(r) (eq. 31: the columns of Ds and
// their r-derivatives of every order until the rank saturates) and, beside it, Chow's Lie algebra
// rank condition on D = span S(r) over the whole configuration space (eq. 29). Ranks are generic
// ranks proved by exact row reduction (each pivot is a provably nonzero expression); the sets
// where the rank drops are the common zeros of all maximal minors (analysis/zero_set.hpp).
// Computed per independent block.
#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "analysis/decomposition.hpp"
#include "analysis/rank_certificate.hpp"
#include "analysis/zero_set.hpp"
#include "model/model.hpp"

namespace pcdgen {

struct RankCondition {
  unsigned rank = 0, dimension = 0;  // generic rank reached, and the dimension it must reach
  unsigned depth = 0;                // derivative order (Lemma 3) or bracket depth (Chow) at saturation
  std::vector<unsigned> growth;      // rank after each order / depth, starting at order 0
  unsigned vectors = 0;              // derivative vectors or brackets generated
  // Per order, one per block: where that order's span loses full rank (components "l = 0").
  std::vector<std::vector<ZeroSet>> singular_set;
  std::vector<std::string> invariant_directions;  // Ωs when not controllable (directions of s)
  bool controllable = false;
  // Per block: the exact-rational-point certificate of the rank, and the coordinates of its rows.
  std::vector<RankCertificate> certificates;
  std::vector<std::vector<std::string>> certificate_rows;
  bool certified() const;  // every block certified at its claimed rank
};

struct Controllability {
  RankCondition lemma3, chow;
  // Where the constraint itself degenerates (its rows lose rank), one set per block with rows.
  // Beside the verdict, as det M is (Decomposition::det_M).
  std::vector<ZeroSet> constraint_singular_set;
  bool agree = false;  // for β = 0 they must (the content of Lemma 3's proof)
};

Controllability analyse_controllability(const Model& model, const Decomposition& d,
                                        const ZeroSetOptions& zero_sets = {});

// True when no component of any of the sets is known (empty, or nothing computed).
bool no_components(const std::vector<ZeroSet>& sets);

}  // namespace pcdgen
