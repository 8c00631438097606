#pragma once
// `pcdgen tune`: the search for gains that stop the closed loop sooner, robustly, within the
// actuator limits and with the spec's certified final error (docs/tuning.md). The spec's own
// setting is candidate 0; the optimiser (tune/optimiser.hpp) proposes the rest; each candidate is
// certified (tune/certification.hpp), rolled out over the optimisation sample (seeds 1 … runs)
// and checked (tune/objective.hpp). The best candidate that meets every constraint is then run,
// beside the spec's setting, on a fresh sample (seeds runs + 1 … runs + validation_runs).
#include <functional>
#include <string>
#include <vector>

#include "analysis/controller_plan.hpp"
#include "model/model.hpp"
#include "tune/certification.hpp"
#include "tune/objective.hpp"
#include "tune/optimiser.hpp"
#include "tune/rollouts.hpp"
#include "tune/search_space.hpp"

namespace pcdgen {

struct TuneSettings {
  SearchOptions search;  // search.controllers: one, or two for a joint search
  ConstraintLimits limits;
  OptimiserSettings optimiser;
  RolloutSettings rollout;   // its arguments: those of every run; tune adds --controller C
  int runs = 16;             // the optimisation sample
  int validation_runs = 32;  // the fresh sample
  double quantile = 0.9;
  // Joint: each controller's unit of the objective; empty: the spec setting's quantiles (candidate
  // 0's). Given when several searches must be compared (one per switching set).
  std::vector<double> objective_units;
};

// One controller's part of a candidate: its certification, its runs on the optimisation sample
// and its constraints.
struct ControllerOutcome {
  std::string controller;
  CandidateSettings settings;
  Rollouts rollouts;
  double quantile_t_stop = 0;
  std::vector<ConstraintCheck> checks;
  bool feasible = false;
};

struct CandidateRecord {
  int index = 0;
  std::string stage;  // spec, global, local
  std::vector<double> values;
  std::vector<ControllerOutcome> controllers;  // in the order of search.controllers
  // One controller: the quantile of t_stop. Joint: the larger of the controllers' quantiles each
  // relative to the spec setting's own (candidate 0's), so neither is traded for the other.
  // Infeasible: a penalty above any feasible value.
  double objective = 0;
  bool feasible = false;  // every constraint of every controller holds
  bool in_box = true;     // the spec's setting may lie outside a stated box: then it is only the baseline
};

struct SampleSummary {
  double quantile = 0, median = 0, worst = 0, peak_u_cmd = 0, limited_fraction = 0;
  int stopped = 0, count = 0;
  bool traction = false;  // the runs report traction; then the worst run's fraction beyond it, and the peak |F|/μN
  double traction_fraction = 0, traction_peak_ratio = 0;
};

// A controller's before/after figures and the limits it was held to.
struct ControllerComparison {
  std::string controller;
  SampleSummary spec_validation, best_validation, spec_optimisation, best_optimisation;
  std::vector<ConstraintCheck> best_validation_checks;
  ConstraintLimits limits;   // as applied: a traction limit of "the spec's level" resolved to a number
  double spec_quantile = 0;  // candidate 0's quantile of t_stop: the joint objective's unit
};

struct TuneResult {
  SearchSpace space;
  std::vector<CandidateRecord> candidates;  // [0]: the spec's setting
  int best = -1;
  OptimiserRun run;
  std::vector<ControllerComparison> comparisons;  // in the order of search.controllers
  bool joint() const { return comparisons.size() > 1; }
};

SampleSummary summarise(const Rollouts& r, double quantile);

using TuneProgress = std::function<void(const TuneResult&)>;

// Throws TuneSettingsError when no candidate meets every constraint (of every controller).
TuneResult tune(const Model& model, const ControllerPlan& plan, const TuneSettings& settings,
                const TuneProgress& progress);

}  // namespace pcdgen
