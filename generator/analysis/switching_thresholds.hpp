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

struct SwitchingThresholds {
  bool available = false;
  std::string reason;  // why not, when not available
  double D = 0;        // manifold separation
  std::string D_source;
  double delta_m = 0;  // strip half-width δm
  std::string delta_m_source;
  double separation = 0;                              // D − 2δm: the distance (28) asks of every σ' in W
  double bs_min = 0, hs_gain = 0, basis_stretch = 0;  // σ(bs), λ̄, c̄
  double eps_v_bound = 0;                             // εv* on ‖ṡ‖ (Lemma 2, strict: εv < εv*)
  double eps_v = 0;
  std::string eps_v_source;
  bool eps_v_above_bound = false;  // the spec's εv exceeds εv*: allowed, flagged
};

// `D`: the separation of the spec's switching manifolds, from `D_source`.
SwitchingThresholds switching_thresholds(const Model& model, const Decomposition& d, const ControlTerms& terms,
                                         double D, const std::string& D_source);

}  // namespace pcdgen
