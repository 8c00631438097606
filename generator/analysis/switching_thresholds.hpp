#pragma once
// Theorem 3's switching thresholds as the generated PBSC uses them. A switch from σ(i) fires only
// when 1) s ∉ L_δo (ϕs > δo), 2) dist(s, G_σ(i)) ≤ δm and 3) ‖ṡ‖ ≤ εv, to a σ' in
// W(s, σ) = {σ' : dist(s, Ḡσ') ≥ D − 2δm} (28), Ḡ the δm-strips; D is the separation of the
// manifolds (`pcdgen design`, or the spec's pbsc.separation).
//
// εv comes from Lemma 2's argument, restated for any basis Ds (the paper assumes DsᵀDs = I, so
// that ‖νs‖ = ‖ṡ‖): with λ̄ the largest generalized eigenvalue of (Hs, DsᵀDs) and c̄ the largest of
// DsᵀDs, κs ≤ ½ λ̄ ‖ṡ‖² and ∫νsᵀbsνs ≥ σ(bs)/c̄ ∫‖ṡ‖², so the dissipation absorbs κs(ti) whenever
// ∫‖ṡ‖² ≥ ‖ṡ(ti)‖ (D − 2δm), which gives εv* = 2 σ(bs) (D − 2δm) / (c̄ λ̄); with an orthonormal
// Ds this is the paper's 2σ[bs]D/σ̄[Hs]. That last step is the paper's, and it does not hold when
// the time to travel D − 2δm is free (a slow traversal has ∫‖ṡ‖² → 0 however far s goes, by
// Cauchy–Schwarz only ∫‖ṡ‖² ≥ (D − 2δm)²/T). So εv* is a heuristic threshold derived from Lemma
// 2's argument, not a bound Lemma 2 proves; the runtime and the reports say so.
//
// c̄ and λ̄ are certified upper bounds over the shape bounds widened to contain the switching
// configurations (analysis/definiteness: t·I − DsᵀDs and t·DsᵀDs − Hs proved positive definite by
// interval arithmetic, block by block), so εv* is never larger than its formula over the bounds. A
// grid over the same domain, corners and edges included, gives the starting t and a cross-check.
#include <string>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "model/model.hpp"

namespace pcdgen {

// How the thresholds were found. `value` is the runtime's struct as the generated PBSC gets it:
// manifold_separation = D, delta_m (δm), separation = D − 2δm (the distance (28) asks of every
// σ' in W), eps_v_bound (εv* on ‖ṡ‖, the heuristic threshold, strict: εv < εv*), eps_v, and the spec's practice
// settings (eps_r, eps_dr, settle).
struct ThresholdDerivation {
  bool available = false;
  std::string reason;  // why not, when not available
  SwitchingThresholds value;
  std::string D_source, delta_m_source, eps_v_source;
  double bs_min = 0, hs_gain = 0, basis_stretch = 0;  // σ(bs), λ̄, c̄
  // c̄ and λ̄ certified (upper bounds over the domain); otherwise they are the grid's maxima.
  bool certified = false;
  std::string bound_method;                               // how c̄ and λ̄ were obtained
  double sampled_hs_gain = 0, sampled_basis_stretch = 0;  // the grid's maxima (≤ the certified ones)
  bool eps_v_above_bound = false;                         // the spec's εv exceeds εv*: allowed, flagged
};

// `D`: the separation of the spec's switching manifolds, from `D_source`.
ThresholdDerivation switching_thresholds(const Model& model, const Decomposition& d, const ControlTerms& terms,
                                         double D, const std::string& D_source);

}  // namespace pcdgen
