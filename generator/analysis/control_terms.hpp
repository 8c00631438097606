#pragma once
// What the controllers of Sec. IV need beyond the decomposition, derived symbolically once:
// the actuation map τ = B(q)u + τ0(q) and its projection SᵀB (full actuation in D, eq. 12),
// ∇V, ∇ϕs and its Hessian (eq. 19, the switching manifolds of eq. 26), the PBVC profile with its
// time derivatives (eq. 24), the PBSC switching set (eq. 25), gains, targets and angle flags.
// Only what follows from the model symbolically: the thresholds and the uncertainty structure are
// derived from these terms into a ControllerPlan (analysis/controller_plan.hpp).
#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/decomposition.hpp"
#include "model/model.hpp"

namespace pcdgen {

// One controller's diagonal gains of eqs. (19), (24), (25): control.gains' with the controller's own
// (control.pbvc.gains, control.pbsc.gains) in their place.
struct DiagonalGains {
  std::vector<double> bs, kp, kd;  // νs, r, r entries
};

struct ControlTerms {
  GiNaC::matrix B, tau0;        // n x inputs, n x 1
  GiNaC::matrix StB;            // (n - p) x inputs: projected actuation
  bool fully_actuated = false;  // rank SᵀB = n - p (generically, by exact row reduction)
  GiNaC::matrix grad_V;         // n x 1
  GiNaC::ex phi_s;
  GiNaC::matrix grad_phi, hess_phi;  // ns x 1, ns x ns
  // The Hessian's entries not structurally zero when ϕs's derivatives come from its barrier
  // factor's product rule (analysis/barrier_factor.hpp), which the exact zero test would have to
  // bring over a common denominator; nothing otherwise (the zero test decides the pattern).
  std::optional<std::vector<std::pair<unsigned, unsigned>>> hess_phi_pattern;
  GiNaC::matrix ro, dro, ddro;                // nr x 1 each, functions of t
  std::vector<GiNaC::matrix> switching;       // nr x 1 each
  GiNaC::matrix target_pbvc, target_pbsc;     // n x 1
  std::vector<double> bs, kp, kd;             // control.gains' diagonal gains (νs, r, r): Gains' defaults
  DiagonalGains pbvc_gains, pbsc_gains;       // each controller's own (the above unless it overrides them)
  Given<StopCriterion> pbvc_stop, pbsc_stop;  // as the spec gives them
  // As the spec gives them (manifold_separation: D); Theorem 3's thresholds derived from them are
  // the controller plan's (analysis/controller_plan.hpp), not part of the symbolic terms.
  Given<SwitchingThresholds> pbsc_thresholds;
};

// Throws SpecErrors for what makes controllers impossible: missing gains, inputs that do not
// actuate D fully, Hs or Hr refuted positive definite inside the bounds, a geometric phase (β ≠ 0)
// unless allowed.
ControlTerms derive_control_terms(const Model& model, const Decomposition& d, bool allow_geometric_phase = false);

}  // namespace pcdgen
