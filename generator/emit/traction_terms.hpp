#pragma once
// What the plant needs at each contact of the spec's traction block (model.traction), as
// expressions the simulator evaluates once per control sample (runtime/pcdgen/traction.hpp):
// the squared force |F|² and the normal force N. The ideal plant enforces As ṡ = 0 exactly, so
// the multipliers λ of
//     M q̈ + C q̇ + ∂V/∂q = τ + Aᵀλ,   A = [As 0],
// are the force each constraint row supplies. With q̇ = S v and q̈ = S v̇ + Ṡ v, the s rows give
// As Asᵀ λ = As (M q̈ + C q̇ + ∂V/∂q − τ)_s, solved block by block of As Asᵀ (one block per robot of
// a formation: the cost per sample stays linear in the robots).
#include <ginac/ginac.h>

#include <vector>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "model/model.hpp"

namespace pcdgen {

struct TractionTerms {
  GiNaC::matrix force2, normal;  // contacts × 1
};

// v, dv: the symbols of v = [νs; ṙ] and v̇; at_dq: q̇ → S v; dq: S v; u: the model's input symbols.
TractionTerms traction_terms(const Model& model, const Decomposition& d, const ControlTerms& c,
                             const std::vector<GiNaC::symbol>& v, const std::vector<GiNaC::symbol>& dv,
                             const GiNaC::exmap& at_dq, const GiNaC::matrix& dq);

// The multipliers λ alone (one per row of As), in the same symbols: what traction_terms() puts
// into the contact forces (tests compare them with closed forms).
GiNaC::matrix constraint_multipliers(const Model& model, const Decomposition& d, const ControlTerms& c,
                                     const std::vector<GiNaC::symbol>& v, const std::vector<GiNaC::symbol>& dv,
                                     const GiNaC::exmap& at_dq, const GiNaC::matrix& dq);

}  // namespace pcdgen
