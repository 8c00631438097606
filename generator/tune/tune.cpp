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

std::vector<std::string> with_controller(const std::string& controller, const std::vector<std::string>& arguments) {
  std::vector<std::string> out = {"--controller", controller};
  out.insert(out.end(), arguments.begin(), arguments.end());
  return out;
}

// One controller's part of a candidate: certified, rolled out, checked.
ControllerOutcome evaluate_controller(const Model& model, const ControllerPlan& plan, const TuneSettings& settings,
                                      ControllerComparison& comparison, const SearchSpace& space,
                                      const std::vector<double>& values) {
  ControllerOutcome c;
  c.controller = comparison.controller;
  const auto [own, own_values] = space.for_controller(c.controller, values);
  c.settings = candidate_settings(model, plan, own, c.controller, own_values);
  if (!c.settings.certification.available) {
    resolve_traction_limit(comparison.limits, c.rollouts);
    c.quantile_t_stop = model.simulation.t_final;
    c.rollouts.t_final = model.simulation.t_final;
    return c;
  }
  c.rollouts = roll_out(settings.rollout, with_controller(c.controller, c.settings.arguments), 1, settings.runs);
  c.quantile_t_stop = t_stop_quantile(c.rollouts, settings.quantile);
  resolve_traction_limit(comparison.limits, c.rollouts);
  c.checks = check_constraints(c.controller, c.settings.certification, c.rollouts, comparison.limits);
  c.feasible = std::all_of(c.checks.begin(), c.checks.end(), [](const ConstraintCheck& k) { return k.holds; });
  return c;
}

// A candidate's controllers, each certified, rolled out and checked.
CandidateRecord evaluate(const Model& model, const ControllerPlan& plan, const TuneSettings& settings,
                         std::vector<ControllerComparison>& comparisons, const SearchSpace& space,
                         const std::vector<double>& values) {
  CandidateRecord c;
  c.values = values;
  c.feasible = true;
  for (ControllerComparison& k : comparisons) {
    c.controllers.push_back(evaluate_controller(model, plan, settings, k, space, values));
    c.feasible = c.feasible && c.controllers.back().feasible;
  }
  return c;
}

// The objective: the quantile (one controller) or the largest relative quantile (joint, in units
// of each controller's spec quantile; the unit is 1 for one controller). An infeasible candidate
// is penalised above any feasible value (≤ t_final in those units) by how far it misses, so the
// optimiser is led back inside.
double objective(const CandidateRecord& c, const std::vector<ControllerComparison>& comparisons) {
  const bool joint = comparisons.size() > 1;
  double worst = 0, ceiling = 0, miss = 0;
  bool certified = true;
  for (std::size_t i = 0; i < comparisons.size(); ++i) {
    const ControllerOutcome& o = c.controllers[i];
    const double unit = joint ? comparisons[i].spec_quantile : 1;
    worst = std::max(worst, o.quantile_t_stop / unit);
    ceiling = std::max(ceiling, o.rollouts.t_final / unit);
    certified = certified && o.settings.certification.available;
    for (const ConstraintCheck& h : o.checks)
      if (!h.holds) miss += std::isfinite(h.value) && h.limit > 0 ? std::abs(h.value - h.limit) / h.limit : 1;
  }
  return !certified ? 3 * ceiling : c.feasible ? worst : ceiling * (2 + std::min(miss, 1e3));
}

// The joint objective's unit: the stated one, else the spec setting's quantile (t_final when it
// has none).
void set_spec_quantiles(std::vector<ControllerComparison>& comparisons, const CandidateRecord& spec,
                        const std::vector<double>& stated) {
  for (std::size_t i = 0; i < comparisons.size(); ++i) {
    const ControllerOutcome& o = spec.controllers[i];
    comparisons[i].spec_quantile = i < stated.size()       ? stated[i]
                                   : o.quantile_t_stop > 0 ? o.quantile_t_stop
                                                           : o.rollouts.t_final;
  }
}

}  // namespace

TuneResult tune(const Model& model, const ControllerPlan& plan, const TuneSettings& settings,
                const TuneProgress& progress) {
  TuneResult result;
  const std::vector<std::string>& controllers = settings.search.controllers;
  for (const std::string& controller : controllers) {
    ControllerComparison k;
    k.controller = controller;
    k.limits = settings.limits;
    result.comparisons.push_back(k);
  }
  if (std::find(controllers.begin(), controllers.end(), "pbsc") != controllers.end() && !plan.thresholds().available)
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
  {
    // The spec's setting first; its quantiles are then the joint objective's units.
    CandidateRecord baseline = evaluate(model, plan, settings, result.comparisons, space, spec);
    set_spec_quantiles(result.comparisons, baseline, settings.objective_units);
    baseline.objective = objective(baseline, result.comparisons);
    record(std::move(baseline), "spec");
  }
  result.run =
      optimise(space.unit(spec), settings.optimiser, [&](const std::vector<double>& unit, const std::string& stage) {
        CandidateRecord c = evaluate(model, plan, settings, result.comparisons, space, space.values(unit));
        c.objective = objective(c, result.comparisons);
        return record(std::move(c), stage);
      });
  // A feasible setting whose quantile run never stops (for some controller) is no setting.
  auto stops = [](const CandidateRecord& c) {
    return std::all_of(c.controllers.begin(), c.controllers.end(),
                       [](const ControllerOutcome& o) { return o.quantile_t_stop < o.rollouts.t_final; });
  };
  if (result.best >= 0 && !stops(result.candidates[static_cast<std::size_t>(result.best)])) result.best = -1;
  if (result.best < 0) {
    std::map<std::string, int> failed;
    int uncertified = 0, tried = 0;
    std::string reason;
    for (const CandidateRecord& c : result.candidates) {
      if (!c.in_box) continue;
      ++tried;
      bool certified = true;
      for (const ControllerOutcome& o : c.controllers) {
        if (!o.settings.certification.available) certified = false, reason = o.settings.certification.reason;
        for (const ConstraintCheck& k : o.checks)
          if (!k.holds) ++failed[result.joint() ? o.controller + " " + k.name : k.name];
      }
      uncertified += certified ? 0 : 1;
    }
    std::string why;
    for (const auto& [name, count] : failed)
      why += fmt::format("{}{} failed {} times", why.empty() ? "" : ", ", name, count);
    if (uncertified > 0)
      why += fmt::format("{}{} could not be certified ({})", why.empty() ? "" : ", ", uncertified, reason);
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
  for (std::size_t i = 0; i < result.comparisons.size(); ++i) {
    ControllerComparison& k = result.comparisons[i];
    const ControllerOutcome &b = best.controllers[i], &s = baseline.controllers[i];
    k.best_optimisation = summarise(b.rollouts, settings.quantile);
    k.spec_optimisation = summarise(s.rollouts, settings.quantile);
    const Rollouts best_fresh = roll_out(settings.rollout, with_controller(k.controller, b.settings.arguments), fresh,
                                         settings.validation_runs);
    k.best_validation = summarise(best_fresh, settings.quantile);
    k.best_validation_checks = check_constraints(k.controller, b.settings.certification, best_fresh, k.limits);
    if (s.settings.certification.available)
      k.spec_validation = summarise(roll_out(settings.rollout, with_controller(k.controller, s.settings.arguments),
                                             fresh, settings.validation_runs),
                                    settings.quantile);
  }
  return result;
}

}  // namespace pcdgen
