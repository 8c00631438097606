#pragma once
// What keeps a candidate's guarantees those of the spec (docs/tuning.md, "Constraints").
//
// Stop level. The stop rule certifies the set {ϕs ≤ ε} (ε: PBVC's ε2, PBSC's δo). When ϕs is
// homogeneous of degree 1 in the tuned gains (ϕs = ks/2·|s − sd|² and every potential of that
// form: checked symbolically, tune/search_space.cpp), the candidate's ϕs' = c·ϕs with
// c = Π k'/k over those gains, so the level ε' = c·ε certifies exactly the same set, and the same
// final error (for ϕs = ks/2·|s − sd|², |s − sd| ≤ √(2ε/ks) = √(2ε'/ks')). Lowering ks with ε
// fixed would certify a √(ks/ks') larger error; tune never does that.
//
// Theorem 3 (PBSC). D is a property of the manifolds and of the region δo ≤ ϕs ≤ ϕs(s0); both
// ends scale with c, so the region, and D, are unchanged (the generator's D for a tuned spec is
// the same: tests/tune/tune_cli_test.sh). λ̄ (of Hs, the inertia of κs = ½ νsᵀHsνs, against
// DsᵀDs) and c̄ (of DsᵀDs) do not depend on the gains, σ(bs') = m·σ(bs) for a multiplier m of
// the diagonal, so the heuristic threshold of Lemma 2's argument (analysis/switching_thresholds.hpp)
// becomes εv*' = 2 σ(bs') (D − 2δm') / (c̄ λ̄). εv' = the same fraction of εv*' the generator
// chose (0.9), or the spec's εv, which must stay
// below εv*'. A candidate whose derivation is unavailable is refused.
#include <string>
#include <utility>
#include <vector>

#include "analysis/controller_plan.hpp"
#include "model/model.hpp"
#include "tune/search_space.hpp"

namespace pcdgen {

struct Certification {
  bool available = false;
  std::string reason;          // when not available
  double potential_scale = 1;  // c: ϕs' = c·ϕs (relative to the spec's controller gains)
  double stop_phi = 0, spec_stop_phi = 0;
  // PBSC, Theorem 3 (0 for PBVC).
  double D = 0, delta_m = 0, separation = 0, eps_v = 0, eps_v_bound = 0;
  double bs_min = 0, hs_gain = 0, basis_stretch = 0;  // σ(bs'), λ̄, c̄
};

// The simulator arguments of a candidate: --gain NAME=VALUE per gain, --stop-phi, and for PBSC
// --delta-m, --eps-v and --separation.
struct CandidateSettings {
  std::vector<std::pair<std::string, double>> gains;  // as passed to --gain
  Certification certification;
  std::vector<std::string> arguments;
};

CandidateSettings candidate_settings(const Model& model, const ControllerPlan& plan, const SearchSpace& space,
                                     const std::string& controller, const std::vector<double>& values);

}  // namespace pcdgen
