#pragma once
// Where a set of spanning vectors loses full rank: Lemma 3's and Chow's singular sets, the
// constraint's own rank-drop set, and the degeneracy set of a null-space basis. The set is the
// common zero set of *all* maximal minors, computed exactly as the minimal associated primes of
// the ideal of the minors with Sᵢ² + Cᵢ² − 1 adjoined per angle (Singular's minAssGTZ), then
// translated back to the spec's names. A gcd of the minors would only see hypersurfaces, and
// would miss common zeros of trigonometric minors (sin θ·f and (1 − cos θ)·g meet at θ = 0).
//
// A coordinate that appears both inside and outside sin/cos (θ and sin θ) is relaxed to three
// independent variables θ, S, C with S² + C² = 1 (analysis/zero_set_transcendental.hpp): an empty
// relaxed set proves the true one empty, and the components that involve θ itself have their real
// roots isolated and certified, or reported as undecided boxes.
//
// Components with no real point are dropped only when that is proved (Sturm, interval bounds).
// Every reported component is checked numerically: a rank drop at a real point on it and full
// rank at a nearby point off it. Parameters take the spec's values, exactly.
#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "model/model.hpp"

namespace pcdgen {

struct ZeroSetComponent {
  std::vector<std::string> equations;     // in the spec's names: "theta = 0", "l1 - l2 = 0"
  std::vector<GiNaC::ex> ideal;           // its prime's generators in the spec's symbols
  int dimension = 0;                      // of the component in the shape space (an angle counts once)
  std::vector<std::string> real_points;   // zero-dimensional components: every real point
  std::string in_bounds = "not decided";  // "yes" | "no" | "not decided": a real point inside the bounds
  bool confirmed = false;                 // rank drop on it and full rank beside it, numerically
  std::string check;                      // that evidence, or why there is none
  // Where a coordinate is both inside and outside sin/cos: boxes that may hold real points but were
  // neither resolved into one certified root nor excluded ("theta in [a, b] (why)").
  std::vector<std::string> undecided;
};

enum class ZeroSetStatus { computed, not_computed, not_applicable };
const char* status_text(ZeroSetStatus s);  // "computed" | "not computed" | "not applicable"

struct ZeroSet {
  ZeroSetStatus status = ZeroSetStatus::not_applicable;
  std::string reason;  // why not computed / not applicable; for computed sets, notes (dropped parts)
  std::string label;   // "block 2" when a system decomposes into blocks
  std::vector<ZeroSetComponent> components;
  bool empty() const { return components.empty(); }
};

struct RankDropProblem {
  std::vector<std::vector<GiNaC::ex>> columns;  // spanning vectors, each of length `dimension`
  unsigned dimension = 0;                       // full rank means rank == dimension
  std::vector<unsigned> shape;                  // the shape coordinates (indices into model.r) in play
  std::string label;
  // Optional: leave out where these vectors lose rank too (their minors' zero set is saturated
  // away), e.g. a basis's degeneracy set without the constraint's own rank-drop set.
  std::vector<std::vector<GiNaC::ex>> exclude_columns;
  unsigned exclude_dimension = 0;
};

struct ZeroSetOptions {
  double seconds = 120;          // wall clock for one batch (one Singular run)
  unsigned max_minors = 100000;  // more maximal minors than this: not computed
};

// Decided without Singular: a nonzero constant maximal minor (after the trig identities).
bool rank_never_drops(const Model& model, const RankDropProblem& problem);

// All problems in one Singular run; results in the order of `problems`.
std::vector<ZeroSet> rank_drop_sets(const Model& model, const std::vector<RankDropProblem>& problems,
                                    const ZeroSetOptions& options = {});

}  // namespace pcdgen
