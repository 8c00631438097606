#pragma once
// The PBSC switching set as a search variable (`pcdgen tune --switching-candidates N`): the first
// N of `pcdgen design`'s D-optimal candidate sets (its distinct local optima, best log det first)
// are a categorical coordinate searched as an outer loop. Each set is put into the spec and the
// spec generated again, so each has its own Theorem 3 certification (its own D, c̄, λ̄ and εv*,
// derived over that set: analysis/switching_thresholds); a set whose thresholds are unavailable
// is refused, never certified with another set's. Every set is tuned from the same start with the
// same seed and budget; the set whose best candidate has the lowest objective on the optimisation
// sample is the result.
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "tune/tune.hpp"

namespace pcdgen {

struct SwitchingSetRun {
  int index = 0;  // 1-based, in design's order
  std::vector<Eigen::VectorXd> points;
  double log_det = 0;
  bool refused = false, tuned = false;
  std::string reason;             // refused: the thresholds' reason; not tuned: tune's message
  double D = 0, eps_v_bound = 0;  // the set's own certification at the spec's gains (candidate 0)
  TuneResult result;              // when tuned
};

// The spec's text with control.pbsc.switching replaced by `points` (re-emitted: comments are not
// kept; numbers with 10 significant digits, as `design --write-spec` writes them).
std::string spec_with_switching_set(const std::string& source, const Model& model,
                                    const std::vector<Eigen::VectorXd>& points);

// The fragment's lines for the set (under control.pbsc, indented by four spaces).
std::string switching_set_fragment(const Model& model, const std::vector<Eigen::VectorXd>& points);

// The objective of a tuned set's best candidate (+∞ when not tuned).
double set_objective(const SwitchingSetRun& run);

std::string switching_sets_markdown(const Model& model, const std::vector<SwitchingSetRun>& runs, int chosen);
nlohmann::json switching_sets_json(const Model& model, const std::vector<SwitchingSetRun>& runs, int chosen);

}  // namespace pcdgen
