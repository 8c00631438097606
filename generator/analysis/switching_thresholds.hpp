#pragma once
// Theorem 3's switching thresholds as the generated PBSC uses them. A switch from σ(i) fires only
// when 1) s ∉ L_δo (ϕs > δo), 2) dist(s, G_σ(i)) ≤ δm and 3) ‖ṡ‖ ≤ εv, to a σ' in
// W(s, σ) = {σ' : dist(s, Ḡσ') ≥ D − 2δm} (28), Ḡ the δm-strips; D is the separation of the
// manifolds (`pcdgen design`, or the spec's pbsc.separation).
//
// εv comes from Lemma 2, restated for any basis Ds (the paper assumes DsᵀDs = I, so that
// ‖νs‖ = ‖ṡ‖): with λ̄ the largest generalized eigenvalue of (Hs, DsᵀDs) and c̄ the largest of
// DsᵀDs over the bounds, κs ≤ ½ λ̄ ‖ṡ‖² and ∫νsᵀbsνs ≥ σ(bs)/c̄ ∫‖ṡ‖² ≥ σ(bs)/c̄ ‖ṡ(ti)‖ (D − 2δm),
// so the dissipation absorbs κs(ti) whenever ‖ṡ(ti)‖ < εv* = 2 σ(bs) (D − 2δm) / (c̄ λ̄). With an
// orthonormal Ds this is the paper's 2σ[bs]D/σ̄[Hs]. λ̄ and c̄ are sampled over the shape bounds.
#include <string>

#include "analysis/decomposition.hpp"
#include "model/model.hpp"

namespace pcdgen {

struct ControlTerms;

// How the thresholds were found. `value` is the runtime's struct as the generated PBSC gets it:
// manifold_separation = D, delta_m (δm), separation = D − 2δm (the distance (28) asks of every
// σ' in W), eps_v_bound (εv* on ‖ṡ‖, Lemma 2, strict: εv < εv*), eps_v, and the spec's practice
// settings (eps_r, eps_dr, settle).
struct ThresholdDerivation {
  bool available = false;
  std::string reason;  // why not, when not available
  SwitchingThresholds value;
  std::string D_source, delta_m_source, eps_v_source;
  double bs_min = 0, hs_gain = 0, basis_stretch = 0;  // σ(bs), λ̄, c̄
  bool eps_v_above_bound = false;                     // the spec's εv exceeds εv*: allowed, flagged
};

// `D`: the separation of the spec's switching manifolds, from `D_source`.
ThresholdDerivation switching_thresholds(const Model& model, const Decomposition& d, const ControlTerms& terms,
                                         double D, const std::string& D_source);

// What the generated PBSC uses: the derived thresholds where they are available, else the spec's
// values (or the defaults) with no separation, no D and no Lemma 2 bound (0: unknown), which the
// simulation summary flags.
SwitchingThresholds generated_thresholds(const ControlTerms& terms);

}  // namespace pcdgen
