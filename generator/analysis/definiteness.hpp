#pragma once
// Positive definiteness of a symmetric matrix of shape coordinates (M, Hs, Hr of one block) over
// the spec's bounds, as a three-valued claim:
//
// - proved: on every box of a subdivision of the bounds, the pivots of LDLᵀ, computed in
//   outward-rounded interval arithmetic (symbolic/interval.hpp) from enclosures of the entries,
//   have a positive lower bound. For every symmetric matrix with entries in those enclosures the
//   LDLᵀ pivots are then positive, so the matrix is positive definite on the whole box.
// - refuted: a rational point inside the bounds where a leading principal minor is ≤ 0, evaluated
//   exactly with GiNaC (Sylvester: a positive definite matrix has every leading minor > 0).
// - not decided: the boxes left after the budget, with the least pivot bound on them and the least
//   pivot found at the points tried.
//
// Shape coordinates the spec bounds range over their bounds; an unbounded one that occurs only in
// arguments k·θ + c of sin and cos over [−π, π] (the entries are 2π-periodic in it); any other
// unbounded one over (−∞, ∞), which interval arithmetic seldom bounds: the claim is then not
// decided unless the matrix does not depend on it.
//
// The same machinery bounds eigenvalues from above: λmax(A, B) < t wherever t·B − A is proved
// positive definite (Theorem 3's c̄ and λ̄, analysis/switching_thresholds).
#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

#include "analysis/witness.hpp"
#include "model/model.hpp"
#include "symbolic/interval.hpp"

namespace pcdgen {

// The coordinates a claim ranges over and the range of each.
struct ShapeDomain {
  std::vector<GiNaC::ex> symbols;
  std::vector<std::string> names;
  std::vector<Interval> range;
  std::vector<bool> angle;   // occurs as the argument of sin/cos: witness points on the unit circle
  std::vector<bool> finite;  // subdivided; an unbounded non-angle coordinate is not
  std::string text() const;  // "l ∈ [0.5, 1.5]; theta ∈ [−π, π] (unbounded, 2π-periodic)"
};

// The shape coordinates (indices into model.r) that `entries` depend on, over their bounds,
// widened to contain `include` (configurations given as values of those same coordinates, in the
// order of `shape`; e.g. the switching set).
ShapeDomain shape_domain(const Model& model, const std::vector<unsigned>& shape, const std::vector<GiNaC::ex>& entries,
                         const std::vector<std::vector<double>>& include = {});

enum class Definite { proved, refuted, not_decided };

struct Definiteness {
  Definite verdict = Definite::not_decided;
  std::string method;              // how it was decided: boxes, domain
  std::optional<Witness> witness;  // refuted: the leading minor, the point and its exact value
  std::string undecided;           // not decided: what was left (boxes, an unbounded coordinate)
  std::string evidence;            // not decided: the least pivot bound and the least pivot found
  unsigned boxes = 0;
};

struct DefinitenessOptions {
  unsigned max_boxes = 256;  // boxes evaluated per matrix; each is one interval LDLᵀ
  unsigned max_points = 12;  // exact evaluations at rational points, looking for a witness
};

// The parameters (and gains) at their spec values: as enclosures, each value v in the doubles
// either side of it (which contain the decimal it was written as), and exactly, as that decimal.
// Built once per analysis: a formation's blocks share them, and building them per block would
// cost O(N) each.
struct ParameterValues {
  explicit ParameterValues(const Model& model);
  IntervalBox intervals;
  GiNaC::exmap exact;
};

// `A` symmetric (its lower triangle is read), entries in the shape coordinates `shape` of a block
// and the parameters (at their spec values; `values` of the model, or built here when null).
// `name` labels the witness ("Hs").
Definiteness positive_definite_on_bounds(const Model& model, const std::vector<unsigned>& shape, const GiNaC::matrix& A,
                                         const std::string& name, const DefinitenessOptions& options = {},
                                         const ParameterValues* values = nullptr);

// A certified upper bound of the largest generalized eigenvalue of (A, B), B positive definite,
// over the bounds widened to `include`: the first t of a ladder above `start` (a sampled value)
// for which t·B − A is proved positive definite on every box. Not certified when no t of the
// ladder is (value: 0).
struct EigenvalueBound {
  bool certified = false;
  double value = 0;
  std::string method;
};
EigenvalueBound largest_eigenvalue_bound(const Model& model, const std::vector<unsigned>& shape, const GiNaC::matrix& A,
                                         const GiNaC::matrix& B, double start,
                                         const std::vector<std::vector<double>>& include = {},
                                         const ParameterValues* values = nullptr);

}  // namespace pcdgen
