#pragma once
// Sec. IV-D: how the uncertain inertial parameters θ (the spec's `uncertain`) enter the controllers.
// With ur a PD law, the passivity-based us of eq. (19) uses θ only through Q̂sr ṙ, and eq. (33)
// writes Qsr ṙ = Dsᵀ Yc2(r, q̇) θ. pcdgen proves the structure that argument needs, exactly:
//   - β = 0 (Lemma 1), so that the decomposed dynamics (9)-(10) hold;
//   - θ is absent from S (so Ds, β: the decomposition is kinematic), from SᵀB and from
//     Sᵀ(τ0 − ∂V/∂q) (the allocation and its δ terms are exact), and
//   - Qsr is affine in θ: every ∂²Qsr/∂θa∂θb is identically zero,
// and then gives ∂Qsr/∂θk (θ-free), from which the runtime forms the regressor
// Y = Dsᵀ Yc2 = [∂Qsr/∂θ1 ṙ, …] of the adaptive PBVC and the bound on ‖Q̃sr‖ of the robust PBSC.
#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "model/model.hpp"

namespace pcdgen {

struct UncertaintyStructure {
  std::vector<unsigned> parameters;  // the θ of eq. (33): indices into model.parameters
  // yes: every condition above proved; no: one refuted (a term proved to depend on θ, or a
  // second derivative proved nonzero), named in reason; not decided: a zero test could not decide.
  Truth verdict = Truth::not_decided;
  std::string reason;               // what failed (names and entries only, no expression text)
  std::vector<GiNaC::matrix> dQsr;  // ∂Qsr/∂θk, nu × nr each, when verdict is yes
  bool available() const { return !parameters.empty() && verdict == Truth::yes; }
};

// From the terms' StB, tau0 and grad_V (the controller plan, analysis/controller_plan.hpp, holds
// the result beside them).
UncertaintyStructure derive_uncertainty(const Model& model, const Decomposition& d, const ControlTerms& terms);

// For `analyze`, which derives no control terms otherwise: the structure with the control terms
// derived for it when some parameter is marked uncertain (not decided, with the reason, where the
// system can have no controllers), and nothing derived when none is.
UncertaintyStructure analyse_uncertainty(const Model& model, const Decomposition& d);

}  // namespace pcdgen
