#include "tune/optimiser.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlopt.hpp>

namespace pcdgen {

namespace {

std::string result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stop value reached";
    case nlopt::FTOL_REACHED:
      return "objective tolerance reached";
    case nlopt::XTOL_REACHED:
      return "step tolerance reached";
    case nlopt::MAXEVAL_REACHED:
      return "evaluations used";
    case nlopt::MAXTIME_REACHED:
      return "time budget used";
    default:
      return "stopped (" + std::to_string(static_cast<int>(r)) + ")";
  }
}

struct OptimiserStage {
  const UnitObjective* objective = nullptr;
  std::string name;
  int evaluations = 0, limit = 0;
  std::chrono::steady_clock::time_point deadline;
  bool timed = false, out_of_time = false;
  double best = HUGE_VAL;
  std::vector<double> best_x;
};

double nlopt_objective(unsigned n, const double* x, double*, void* data) {
  OptimiserStage& s = *static_cast<OptimiserStage*>(data);
  if (s.evaluations >= s.limit || (s.timed && std::chrono::steady_clock::now() >= s.deadline)) {
    s.out_of_time = s.evaluations < s.limit;
    throw nlopt::forced_stop();
  }
  std::vector<double> unit(x, x + n);
  const double f = (*s.objective)(unit, s.name);
  ++s.evaluations;
  if (f < s.best) s.best = f, s.best_x = unit;
  return f;
}

nlopt::result run_stage(nlopt::opt& opt, OptimiserStage& stage, std::vector<double> x) {
  opt.set_min_objective(nlopt_objective, &stage);
  opt.set_lower_bounds(std::vector<double>(x.size(), 0.0));
  opt.set_upper_bounds(std::vector<double>(x.size(), 1.0));
  opt.set_maxeval(stage.limit + 1);  // the stage's own count stops it (forced_stop) at the limit
  double f = 0;
  try {
    return opt.optimize(x, f);
  } catch (const nlopt::forced_stop&) {
    return stage.out_of_time ? nlopt::MAXTIME_REACHED : nlopt::MAXEVAL_REACHED;
  } catch (const nlopt::roundoff_limited&) {
    return nlopt::XTOL_REACHED;
  }
}

}  // namespace

OptimiserRun optimise(const std::vector<double>& start, const OptimiserSettings& settings,
                      const UnitObjective& objective) {
  OptimiserRun out;
  const auto n = static_cast<unsigned>(start.size());
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(settings.seconds > 0 ? settings.seconds : 0));
  const int global_limit = std::max(1, static_cast<int>(std::lround(settings.global_share * settings.evaluations)));
  nlopt::srand(settings.seed);
  OptimiserStage global;
  global.objective = &objective, global.name = "global", global.limit = global_limit;
  global.deadline = deadline, global.timed = settings.seconds > 0;
  nlopt::opt crs(nlopt::GN_CRS2_LM, n);
  // A population smaller than NLopt's 10(n + 1) leaves evaluations for the search itself.
  crs.set_population(std::max(n + 2, std::min(10 * (n + 1), static_cast<unsigned>(global_limit / 2))));
  out.global_result = result_text(run_stage(crs, global, start));
  out.global_evaluations = global.evaluations;
  out.budget_exhausted = global.out_of_time;
  const int local_limit = settings.evaluations - global.evaluations;
  if (local_limit > 0 && !out.budget_exhausted && !global.best_x.empty()) {
    OptimiserStage local;
    local.objective = &objective, local.name = "local", local.limit = local_limit;
    local.deadline = deadline, local.timed = settings.seconds > 0;
    nlopt::opt bobyqa(nlopt::LN_BOBYQA, n);
    bobyqa.set_initial_step(std::vector<double>(n, 0.1));
    bobyqa.set_xtol_rel(1e-3);
    out.local_result = result_text(run_stage(bobyqa, local, global.best_x));
    out.local_evaluations = local.evaluations;
    out.budget_exhausted = local.out_of_time;
  }
  return out;
}

}  // namespace pcdgen
