#pragma once
// Every function body of a system's generated header as symbolic data, before any text: each
// body's inputs, outputs (typed entries, emit/indexed.hpp) and values. The physics is stated
// here, once: q̇ = S v (eq. 6) and the dynamic terms at it, the projected forces Sᵀτ of eq. (12),
// v̇ = (Sᵀτ − Q v)/H_ii for diagonal Hs and Hr (eqs. 9-10), the allocation's blocks, ϕs and its
// derivatives, the contact forces and Sec. IV-D's ∂Qsr/∂θk. The header's view model
// (emit/header_view.hpp) renders them.
#include <ginac/ginac.h>

#include <optional>
#include <vector>

#include "analysis/controller_plan.hpp"
#include "analysis/decomposition.hpp"
#include "emit/edge_loop.hpp"
#include "emit/emit_choices.hpp"
#include "emit/function_body.hpp"
#include "emit/stored_patterns.hpp"
#include "emit/system_names.hpp"
#include "model/model.hpp"

namespace pcdgen {

// A body of ϕs, its gradient or its Hessian, with what the edge loop proves it against.
struct PotentialBody {
  FunctionBody body;
  GiNaC::ex phi;
  EdgeOutputs outputs;
};

// The traction block's contacts: |F|² at (q, v, v̇, u) and N at (q, v) as two bodies, so that N,
// where it depends on the parameters alone (normal_fixed), is evaluated once per run.
struct TractionBodies {
  FunctionBody force2, normal;
  bool normal_fixed = false;
};

struct SystemBodies {
  FunctionBody inertia, coriolis, constraint, kinematics, dynamic_terms, actuation;
  // Everything the control step needs at one state (q, v), one CSE over all of it.
  FunctionBody state_terms;
  // Hs and Hr diagonal with no structurally zero pivot (and not --solved-dynamics): v̇ in one
  // body, from the inputs u or from given projected forces; otherwise one RK4 stage's terms.
  bool diagonal_inertia = false;
  std::optional<FunctionBody> diagonal_dynamics, projected_diagonal_dynamics, stage_terms;
  // 1/H_ii of the pivots of the parameters alone, computed once for each P.
  FunctionBody parameter_terms;
  unsigned constant_pivots = 0;
  FunctionBody potential_gradient;
  // The allocation (eq. 12): SᵀB's square blocks inverted symbolically, or zeros for the runtime's
  // factorisation.
  FunctionBody allocation;
  bool allocation_by_blocks = false;
  std::size_t allocation_block_count = 1;
  PotentialBody phi_s, phi_s_gradient, phi_s_derivatives;
  FunctionBody profile, targets, initial_state;
  std::vector<FunctionBody> switching_cases;              // r_σ, one per switching configuration, never looped
  std::optional<FunctionBody> qsr_parameter_derivatives;  // Sec. IV-D, where the structure is proved
  std::optional<TractionBodies> traction;                 // the contact forces, with a traction block
};

SystemBodies system_bodies(const Model& model, const Decomposition& d, const ControllerPlan& plan,
                           const SystemNames& names, const StoredPatterns& patterns, const EmitChoices& choices);

}  // namespace pcdgen
