#pragma once
// The optimiser: NLopt (the only file that includes it; pcdgen_tune links it privately), over the
// unit cube of the search space. First a seeded global derivative-free stage (GN_CRS2_LM,
// controlled random search with local mutation), then a local one (LN_BOBYQA) from the best point
// found. The objective is called one candidate at a time, so the order of candidates, and with it
// every output, depends only on the seed and the objective's values.
#include <functional>
#include <string>
#include <vector>

namespace pcdgen {

struct OptimiserSettings {
  unsigned seed = 1;
  int evaluations = 60;       // both stages together
  double global_share = 0.6;  // of the evaluations, for the global stage
  double seconds = 0;         // > 0: the wall-clock budget (stops a stage early)
};

// Returns the objective of a point of the unit cube; stage is "global" or "local".
using UnitObjective = std::function<double(const std::vector<double>& unit, const std::string& stage)>;

struct OptimiserRun {
  int global_evaluations = 0, local_evaluations = 0;
  std::string global_result, local_result;  // NLopt's return codes, for the report
  bool budget_exhausted = false;
};

// `start` is the spec's point (a global stage starts from it, the local one from the best).
OptimiserRun optimise(const std::vector<double>& start, const OptimiserSettings& settings,
                      const UnitObjective& objective);

}  // namespace pcdgen
