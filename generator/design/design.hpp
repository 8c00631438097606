#pragma once
// `pcdgen design`: Theorem 4 made constructive. Given a spec, choose the PBSC switching
// configurations {r_σ} inside the shape bounds, and optionally PBVC profile gains, by D-optimal
// design (maximise log det of the excitation Gramian on range K, exact gradients from GiNaC's
// ∂Ds/∂r), and measure the separation distance D of Theorem 3 between the switching manifolds.
// Every result stands next to the spec's own hand-chosen values.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "analysis/gramian.hpp"  // spec_switching_points
#include "analysis/navigation.hpp"
#include "design/nlp.hpp"
#include "model/model.hpp"

namespace pcdgen {

struct DesignOptions {
  int points = 0;       // switching configurations; 0: design.points, else the spec's count
  int starts = 8;       // Ipopt runs from deterministic starting points; the best is kept
  double window = 0;    // profile Gramian horizon [s]; 0: design.window, else simulation.t_final
  double delta_o = -1;  // Theorem 3's level δo; < 0: the PBSC stop threshold on ϕs
  bool profile = true;  // design the profile gains listed in design.vary
  bool separation = true;
  bool exact_hessian = true;  // separation problems: Newton with GiNaC's third derivatives of ϕs
  NlpOptions nlp;
};

// One Ipopt optimisation, summarised over its starts.
struct SolverSummary {
  int starts = 0, converged = 0, iterations = 0;
  std::string status;  // of the best run, or why none converged
};

struct SwitchingDesign {
  bool evaluated = false;
  std::string reason;                   // why not, when not evaluated
  std::vector<Eigen::VectorXd> points;  // designed r_σ, sorted
  // The distinct local optima of the starts, best log det first (candidates[0] = points): the
  // D-optimal candidate sets `pcdgen tune --switching-candidates` searches over.
  std::vector<std::vector<Eigen::VectorXd>> candidates;
  std::vector<double> candidate_log_dets;
  double log_det = 0, margin = 0;            // of the design, on range K
  bool separated = false;                    // stacked Ds(r_σ)ᵀK full column rank: G_σ meet only at s_d
  bool hand_given = false;                   // the spec has its own switching set
  double hand_log_det = 0, hand_margin = 0;  // log det = -inf (as -1e300) when singular
  unsigned dimension = 0;                    // dim range K
  SolverSummary solver;
};

struct ProfileDesign {
  bool evaluated = false;
  std::string reason;
  std::vector<std::string> names;
  std::vector<double> values, hand_values, lower, upper;
  double window = 0;
  double log_det = 0, margin = 0, hand_log_det = 0, hand_margin = 0;
  bool excited = false;  // condition (23): the averaged Gramian is positive definite on range K
  SolverSummary solver;
};

// Theorem 3's separation (28): D = min over s ∈ G_σ with δo ≤ ϕs(s) ≤ ϕs(s0) of
// max over σ' ≠ σ of dist(s, G_σ'), solved as one NLP per σ (epigraph form) from several starts.
struct SeparationDistance {
  bool evaluated = false;
  std::string reason;
  std::string of;  // "design" or "spec": which switching set
  double D = 0, delta_o = 0, phi_max = 0;
  unsigned sigma = 0;             // the manifold where the minimum is attained (1-based)
  Eigen::VectorXd witness;        // the s attaining it
  double delta_m = -1;            // the spec's strip half-width δm, if any
  double strip_separation = 0;    // D − 2δm: the strips' separation with the spec's δm
  double hs_max = 0, bs_min = 0;  // hs_max: c̄ λ̄ of analysis/switching_thresholds.hpp (σ̄(Hs) when DsᵀDs = I)
  double eps_v_bound = 0;  // Lemma 2: εv < 2 σ(bs) (D − 2δm) / (c̄ λ̄) (with δm = D/4 if the spec's is too wide)
  double eps_v_delta_m = 0;  // the δm used for that bound
  double eps_v = -1;         // the spec's εv, if any
  SolverSummary solver;
  // A critical point of ϕs in the band δo ≤ ϕs ≤ ϕs(s0) (the saddles obstacles create): ∇ϕs = 0
  // there puts it on every G_σ, so the minimum over the band is 0, whatever Ipopt's local search
  // found near s_d, and (28) fails on the start's level set. The lowest such point, if any.
  bool meets_at_critical_point = false;
  Eigen::VectorXd critical_point;
  double critical_phi = 0;
  std::string critical_kind;
};

struct Design {
  SwitchingDesign switching;
  ProfileDesign profile;
  SeparationDistance separation_design, separation_spec;
};

SwitchingDesign design_switching_set(const Model& model, const Decomposition& d, const DesignOptions& options);
ProfileDesign design_profile(const Model& model, const Decomposition& d, const DesignOptions& options);
SeparationDistance separation_distance(const Model& model, const Decomposition& d, const ControlTerms& terms,
                                       const std::vector<Eigen::VectorXd>& points, const DesignOptions& options);

// `navigation`: the spec's critical points of ϕs if the caller has them (analyze does), else they
// are searched here when the spec has obstacles.
Design design_system(const Model& model, const Decomposition& d, const ControlTerms& terms,
                     const DesignOptions& options, const NavigationAnalysis* navigation = nullptr);

}  // namespace pcdgen
