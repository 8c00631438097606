#pragma once
// Theorem 4 made quantitative: how well a PBSC switching set or a PBVC profile excites the
// directions of S. With a quadratic ϕs of Hessian K, the switching manifolds G_σ of eq. (26) meet
// only at s_d iff the stacked Ds(r_σ)ᵀK has full column rank (on the range of K, so formations,
// whose K = ks L⊗I is singular along rigid translations, are judged on what ϕs constrains), i.e.
// iff the excitation Gramian G = Σ_σ K Ds(r_σ) Ds(r_σ)ᵀ K is positive definite there; for a
// profile, G = (1/T)∫₀ᵀ K Ds(r_o(t)) Ds(r_o(t))ᵀ K dt (condition 23). The margin is λ_min(G),
// evaluated at the default parameters, in the report's Ds basis. Where ϕs is not quadratic the
// Gramian is unweighted (K = I): it still says whether the set excites every direction of S, and
// the separation distance of Theorem 3 (design/separation.hpp) says the rest.
#include <optional>
#include <string>

#include "analysis/decomposition.hpp"
#include "model/model.hpp"

namespace pcdgen {

struct ExcitationMargin {
  bool evaluated = false;
  std::string reason;      // why not, when not evaluated
  double margin = 0;       // λ_min of the Gramian on range(K)
  unsigned dimension = 0;  // dim range(K)
  bool full_rank = false;  // condition (28) / (23) holds (margin > 1e-9 relative to λ_max)
  bool weighted = true;    // by K (quadratic ϕs); unweighted otherwise
};

struct Excitation {
  ExcitationMargin switching_set, profile;
  double profile_window = 0;  // T of the profile average [s]
};

Excitation analyse_excitation(const Model& model, const Decomposition& d);

}  // namespace pcdgen
