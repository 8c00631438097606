#pragma once
// What the controllers of Sec. IV need beyond the decomposition, derived symbolically once:
// the actuation map τ = B(q)u + τ0(q) and its projection SᵀB (full actuation in D, eq. 12),
// ∇V, ∇ϕs and its Hessian (eq. 19, the switching manifolds of eq. 26), the PBVC profile with its
// time derivatives (eq. 24), the PBSC switching set (eq. 25), gains, targets and angle flags.
#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

#include "analysis/decomposition.hpp"
#include "analysis/switching_thresholds.hpp"
#include "model/model.hpp"

namespace pcdgen {

struct ControlTerms {
  GiNaC::matrix B, tau0;        // n x inputs, n x 1
  GiNaC::matrix StB;            // (n - p) x inputs: projected actuation
  bool fully_actuated = false;  // rank SᵀB = n - p (generically, by exact row reduction)
  GiNaC::matrix grad_V;         // n x 1
  GiNaC::ex phi_s;
  GiNaC::matrix grad_phi, hess_phi;        // ns x 1, ns x ns
  GiNaC::matrix ro, dro, ddro;             // nr x 1 each, functions of t
  std::vector<GiNaC::matrix> switching;    // nr x 1 each
  GiNaC::matrix target_pbvc, target_pbsc;  // n x 1
  std::vector<double> bs, kp, kd;          // diagonal gains (νs, r, r)
  std::vector<bool> r_is_angle;            // compared modulo 2π with its targets
  std::optional<double> stop_kappa_pbvc, stop_phi_pbvc, stop_kappa_pbsc, stop_phi_pbsc;
  std::optional<double> pbsc_delta_m, pbsc_eps_v, pbsc_eps_r, pbsc_separation;
  std::optional<double> pbsc_eps_dr;
  std::optional<bool> pbsc_settle;
  // Theorem 3's thresholds as emitted (analysis/switching_thresholds.hpp), set by the pipeline.
  std::optional<SwitchingThresholds> thresholds;
};

// Throws SpecErrors for what makes controllers impossible: missing gains, inputs that do not
// actuate D fully, a geometric phase (β ≠ 0) unless allowed.
ControlTerms derive_control_terms(const Model& model, const Decomposition& d, bool allow_geometric_phase = false);

}  // namespace pcdgen
