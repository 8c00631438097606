#include "tune/tune.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace pcdgen {

SampleSummary summarise(const Rollouts& r, double quantile) {
  SampleSummary s;
  s.count = static_cast<int>(r.runs.size());
  s.quantile = t_stop_quantile(r, quantile);
  s.median = t_stop_quantile(r, 0.5);
  s.worst = t_stop_quantile(r, 1.0);
  for (const RunOutcome& o : r.runs) {
    s.stopped += o.stopped ? 1 : 0;
    s.peak_u_cmd = std::max(s.peak_u_cmd, o.peak_u_cmd);
    s.limited_fraction = std::max(s.limited_fraction, o.limited_fraction);
    s.traction = s.traction || o.traction;
    s.traction_fraction = std::max(s.traction_fraction, o.traction_fraction);
    s.traction_peak_ratio = std::max(s.traction_peak_ratio, o.traction_peak_ratio);
  }
  return s;
}

namespace {

// The traction limit "the spec's level": the worst run of the spec's setting (candidate 0), or 0
// when that setting could not run. Fixed once, so every later candidate meets the same number.
void resolve_traction_limit(ConstraintLimits& limits, const Rollouts& spec_runs) {
  if (limits.max_traction_fraction >= 0) return;
  limits.max_traction_fraction = 0;
  for (const RunOutcome& o : spec_runs.runs)
    limits.max_traction_fraction = std::max(limits.max_traction_fraction, o.traction_fraction);
}

// A candidate's objective; an infeasible one is penalised above any feasible value (≤ t_final)
// by how far it misses, so the optimiser is led back inside.
CandidateRecord evaluate(const Model& model, const ControllerPlan& plan, const TuneSettings& settings,
                         ConstraintLimits& limits, const SearchSpace& space, const std::vector<double>& values) {
  CandidateRecord c;
  c.values = values;
  c.settings = candidate_settings(model, plan, space, settings.search.controller, values);
  if (!c.settings.certification.available) {
    resolve_traction_limit(limits, c.rollouts);
    c.objective = 3 * model.simulation.t_final;
    c.quantile_t_stop = model.simulation.t_final;
    return c;
  }
  c.rollouts = roll_out(settings.rollout, c.settings.arguments, 1, settings.runs);
  c.quantile_t_stop = t_stop_quantile(c.rollouts, settings.quantile);
  resolve_traction_limit(limits, c.rollouts);
  c.checks = check_constraints(settings.search.controller, c.settings.certification, c.rollouts, limits);
  c.feasible = std::all_of(c.checks.begin(), c.checks.end(), [](const ConstraintCheck& k) { return k.holds; });
  double miss = 0;
  for (const ConstraintCheck& k : c.checks)
    if (!k.holds) miss += std::isfinite(k.value) && k.limit > 0 ? std::abs(k.value - k.limit) / k.limit : 1;
  c.objective = c.feasible ? c.quantile_t_stop : c.rollouts.t_final * (2 + std::min(miss, 1e3));
  return c;
}

}  // namespace

TuneResult tune(const Model& model, const ControllerPlan& plan, const TuneSettings& settings,
                const TuneProgress& progress) {
  TuneResult result;
  result.limits = settings.limits;
  if (settings.search.controller == "pbsc" && !plan.thresholds().available)
    throw TuneSettingsError("PBSC candidates cannot be certified: Theorem 3's thresholds are not available for " +
                            model.system + " (" + plan.thresholds().reason + ")");
  result.space = search_space(model, plan, settings.search);
  const SearchSpace& space = result.space;
  auto record = [&](CandidateRecord c, const std::string& stage) {
    c.index = static_cast<int>(result.candidates.size());
    c.stage = stage;
    for (std::size_t i = 0; i < space.size(); ++i)
      c.in_box = c.in_box && c.values[i] >= space.coordinates[i].lower && c.values[i] <= space.coordinates[i].upper;
    const bool better =
        c.feasible && c.in_box && (result.best < 0 || c.objective < result.candidates[result.best].objective);
    result.candidates.push_back(std::move(c));
    if (better) result.best = result.candidates.back().index;
    if (progress) progress(result);
    return result.candidates.back().objective;
  };
  const std::vector<double> spec = space.spec_values();
  record(evaluate(model, plan, settings, result.limits, space, spec), "spec");
  result.run =
      optimise(space.unit(spec), settings.optimiser, [&](const std::vector<double>& unit, const std::string& stage) {
        return record(evaluate(model, plan, settings, result.limits, space, space.values(unit)), stage);
      });
  // A feasible setting whose quantile run never stops is no setting: count it as none.
  if (result.best >= 0 && !(result.candidates[static_cast<std::size_t>(result.best)].quantile_t_stop <
                            result.candidates[static_cast<std::size_t>(result.best)].rollouts.t_final))
    result.best = -1;
  if (result.best < 0) {
    std::map<std::string, int> failed;
    int uncertified = 0, tried = 0;
    for (const CandidateRecord& c : result.candidates) {
      if (!c.in_box) continue;
      ++tried;
      if (!c.settings.certification.available) ++uncertified;
      for (const ConstraintCheck& k : c.checks)
        if (!k.holds) ++failed[k.name];
    }
    std::string why;
    for (const auto& [name, count] : failed)
      why += fmt::format("{}{} failed {} times", why.empty() ? "" : ", ", name, count);
    if (uncertified > 0)
      why += fmt::format("{}{} could not be certified ({})", why.empty() ? "" : ", ", uncertified,
                         result.candidates.front().settings.certification.reason);
    int slow = 0;
    for (const CandidateRecord& c : result.candidates)
      if (c.in_box && c.feasible) ++slow;
    if (slow > 0)
      why +=
          fmt::format("{}{} met them but did not stop within t_final at the quantile", why.empty() ? "" : ", ", slow);
    throw TuneSettingsError(
        fmt::format("no candidate of the {} in the search box meets every constraint and stops: {}", tried, why));
  }
  const unsigned fresh = static_cast<unsigned>(settings.runs) + 1;
  const CandidateRecord& best = result.candidates[static_cast<std::size_t>(result.best)];
  const CandidateRecord& baseline = result.candidates.front();
  result.best_optimisation = summarise(best.rollouts, settings.quantile);
  result.spec_optimisation = summarise(baseline.rollouts, settings.quantile);
  const Rollouts best_fresh = roll_out(settings.rollout, best.settings.arguments, fresh, settings.validation_runs);
  result.best_validation = summarise(best_fresh, settings.quantile);
  result.best_validation_checks =
      check_constraints(settings.search.controller, best.settings.certification, best_fresh, result.limits);
  if (baseline.settings.certification.available)
    result.spec_validation = summarise(
        roll_out(settings.rollout, baseline.settings.arguments, fresh, settings.validation_runs), settings.quantile);
  return result;
}

}  // namespace pcdgen
