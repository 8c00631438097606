#pragma once
// Entries of mechanics (rational functions of shape coordinates, sin and cos of angles, physical
// parameters) as polynomials over ℚ in the variables of a computer-algebra ring: each plain
// coordinate becomes x<i>, each angle θ the pair S<i> = sin θ, C<i> = cos θ with S² + C² − 1
// adjoined by the caller. Parameters take the spec's values as exact decimals (0.2 is 1/5).
//
// The variable names are ours (x1, S1, C1, ...), never the spec's, so a polynomial's text can be
// handed to another program (Singular) without any spec string in it.
#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

#include "model/model.hpp"

namespace pcdgen {

struct RingVariable {
  GiNaC::symbol symbol;  // the ring's own variable (x1, S1, C1)
  GiNaC::ex coordinate;  // the spec's coordinate it stands for
  std::string name;      // the spec's name, for reports
  enum class Kind { plain, sine, cosine } kind = Kind::plain;
  unsigned angle = 0;  // index of the coordinate among the ring's shape coordinates
  // The coordinate appears both inside and outside sin/cos (θ and sin θ): the ring treats θ, S, C
  // as independent (with S² + C² = 1), a relaxation whose zero sets contain the true ones.
  bool mixed = false;
  double lower = 0, upper = 0;  // bounds of the coordinate (angles: of θ itself)
  bool bounded = false;
};

class TrigRing {
 public:
  // `shape` are the coordinates the entries may depend on (indices into model.r).
  TrigRing(const Model& model, const std::vector<unsigned>& shape);

  // The entry as a polynomial in the ring, or nullopt with `why` when it is not one (a function
  // other than sin/cos of a coordinate, an inexact number). A coordinate used both inside and
  // outside sin/cos gets x, S and C (see RingVariable::mixed).
  // Denominators are returned separately: e == numerator / denominator.
  struct Fraction {
    GiNaC::ex numerator, denominator;
  };
  std::optional<Fraction> to_ring(const GiNaC::ex& e, std::string& why);

  // Ring polynomial back to the spec's symbols (S -> sin θ, C -> cos θ).
  GiNaC::ex to_spec(const GiNaC::ex& p) const;

  // The variables actually used so far, in a fixed order: plain, then (S, C) per angle.
  std::vector<RingVariable> variables() const;
  std::vector<GiNaC::ex> circle_relations() const;  // S² + C² − 1 per angle in use
  bool has_mixed() const;                           // some coordinate is both x and (S, C)
  GiNaC::symtab symbol_table() const;               // name -> ring symbol, for reading Singular's output

 private:
  GiNaC::ex to_polynomial(const GiNaC::ex& e, std::string& why);
  const Model& model_;
  std::vector<unsigned> shape_;
  GiNaC::exmap parameters_;
  std::vector<GiNaC::symbol> plain_, sine_, cosine_;  // one per shape coordinate
  std::vector<bool> used_plain_, used_angle_;
};

// The exact rational a double was written as (shortest round-trip decimal): 0.2 -> 1/5.
GiNaC::numeric decimal_rational(double v);

}  // namespace pcdgen
