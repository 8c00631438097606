#include "tune/tune_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "spec/diagnostic.hpp"

namespace pcdgen {

namespace {

std::string controller_title(const std::string& c) { return c == "pbvc" ? "PBVC" : c == "pbsc" ? "PBSC" : c; }
std::string g(double v) { return fmt::format("{:.10g}", v); }

const CandidateRecord& best_of(const TuneResult& r) { return r.candidates[static_cast<std::size_t>(r.best)]; }

std::string controllers_title(const TuneResult& r) {
  std::string out;
  for (const ControllerComparison& k : r.comparisons)
    out += (out.empty() ? "" : " and ") + controller_title(k.controller);
  return out;
}

// The outcome of controller `controller` in candidate c (a PBSC δm lives in PBSC's certification).
const ControllerOutcome* outcome(const CandidateRecord& c, const std::string& controller) {
  for (const ControllerOutcome& o : c.controllers)
    if (o.controller == controller) return &o;
  return nullptr;
}

// A coordinate's value as the spec writes it: a scalar gain, a bs/kp/kd list, δm (absolute).
std::string spec_form(const TuneCoordinate& k, const CandidateRecord& c, double value) {
  if (k.kind == CoordinateKind::scalar_gain) return g(value);
  if (k.kind == CoordinateKind::delta_m) {
    const ControllerOutcome* o = outcome(c, "pbsc");
    return g(o ? o->settings.certification.delta_m : 0);
  }
  std::string list;
  for (double e : k.entries) list += (list.empty() ? "" : ", ") + g(value * e);
  return "[" + list + "]";
}

// |F|/μN: infinite where a contact's N ≤ 0, which JSON cannot hold as a number.
nlohmann::json ratio_json(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json("inf"); }

nlohmann::json summary_json(const SampleSummary& s) {
  return {{"quantile_t_stop", s.quantile},
          {"median_t_stop", s.median},
          {"worst_t_stop", s.worst},
          {"stopped", s.stopped},
          {"runs", s.count},
          {"peak_u_cmd", s.peak_u_cmd},
          {"samples_at_limit", s.limited_fraction},
          {"samples_beyond_traction", s.traction ? nlohmann::json(s.traction_fraction) : nlohmann::json(nullptr)},
          {"traction_peak_ratio", s.traction ? ratio_json(s.traction_peak_ratio) : nlohmann::json(nullptr)}};
}

// One controller's part of a candidate in the log.
nlohmann::json outcome_json(const ControllerOutcome& o) {
  const Certification& k = o.settings.certification;
  nlohmann::json checks = nlohmann::json::array();
  for (const ConstraintCheck& h : o.checks)
    checks.push_back({{"name", h.name}, {"value", h.value}, {"limit", h.limit}, {"holds", h.holds}});
  nlohmann::json runs = nlohmann::json::array();
  for (const RunOutcome& r : o.rollouts.runs)
    runs.push_back({{"seed", r.seed},
                    {"stopped", r.stopped},
                    {"t_stop", r.t_stop},
                    {"peak_u_cmd", r.peak_u_cmd},
                    {"limited_fraction", r.limited_fraction},
                    {"phi_s_final", r.phi_s_final},
                    {"traction", r.traction ? nlohmann::json{{"exceeded_fraction", r.traction_fraction},
                                                             {"peak_ratio", ratio_json(r.traction_peak_ratio)}}
                                            : nlohmann::json(nullptr)}});
  return {{"controller", o.controller},
          {"quantile_t_stop", o.quantile_t_stop},
          {"feasible", o.feasible},
          {"constraints", checks},
          {"certification",
           {{"available", k.available},
            {"reason", k.reason},
            {"potential_scale", k.potential_scale},
            {"stop_phi", k.stop_phi},
            {"spec_stop_phi", k.spec_stop_phi},
            {"simulator_stop_phi", o.rollouts.stop_phi},
            {"D", k.D},
            {"delta_m", k.delta_m},
            {"separation", k.separation},
            {"eps_v", k.eps_v},
            {"eps_v_bound", k.eps_v_bound},
            {"bs_min", k.bs_min},
            {"hs_gain", k.hs_gain},
            {"basis_stretch", k.basis_stretch}}},
          {"t_final", o.rollouts.t_final},
          {"runs", runs}};
}

}  // namespace

std::string tune_fragment(const Model& model, const TuneResult& r, const TuneReportContext& x) {
  const CandidateRecord& best = best_of(r);
  const CandidateRecord& spec = r.candidates.front();
  std::string out = fmt::format("# pcdgen tune for {} ({}), {}: merge into the spec.\n", model.system,
                                escape_control(model.file), controllers_title(r));
  for (std::size_t i = 0; i < r.comparisons.size(); ++i) {
    const ControllerComparison& k = r.comparisons[i];
    out += fmt::format(
        "# {}p{:g} of t_stop over {} runs: {:.4g} s (spec's setting: {:.4g} s); on {} fresh runs: {:.4g} s (spec's: "
        "{:.4g} s).\n",
        r.joint() ? controller_title(k.controller) + ": " : "", 100 * x.quantile, x.runs,
        best.controllers[i].quantile_t_stop, spec.controllers[i].quantile_t_stop, x.validation_runs,
        k.best_validation.quantile, k.spec_validation.quantile);
  }
  out += fmt::format("# Tuned by: pcdgen tune {} {}\n", escape_control(model.file), escape_control(x.command));
  // Shared gains go to control.gains (one value each, for both controllers); each controller's own,
  // bs, kp and kd among them, to its block, so the other controller keeps its gains.
  std::string shared;
  std::map<std::string, std::string> own, delta_m;
  for (std::size_t i = 0; i < r.space.size(); ++i) {
    const TuneCoordinate& k = r.space.coordinates[i];
    const std::string value = spec_form(k, best, best.values[i]);
    if (k.kind == CoordinateKind::delta_m)
      delta_m[k.owner] = value;
    else if (k.owner.empty())
      shared += fmt::format("    {}: {}\n", k.gain, value);
    else
      own[k.owner] += fmt::format("      {}: {}\n", k.gain, value);
  }
  out += "control:\n";
  if (!shared.empty())
    out += "  # Shared by both controllers: one value each, tuned for both at once.\n  gains:\n" + shared;
  for (const ControllerOutcome& o : best.controllers) {
    const Certification& c = o.settings.certification;
    out += fmt::format("  {}:\n", o.controller);
    if (own.count(o.controller))
      out += fmt::format("    # This controller's own gains{}.\n    gains:\n",
                         r.joint() ? "" : " (bs, kp and kd too: the other controller keeps the spec's)") +
             own[o.controller];
    out += fmt::format("    # The stop level scaled with ϕs (×{:.6g}): the same certified set as the spec's.\n",
                       c.potential_scale);
    // All 17 digits: rounded to fewer, the level could certify a set larger than the spec's.
    out += fmt::format("    stop: {{phi: {:.17g}}}\n", c.stop_phi);
    if (delta_m.count(o.controller)) out += fmt::format("    delta_m: {}\n", delta_m[o.controller]);
    if (o.controller == "pbsc") out += x.pbsc_fragment;
  }
  return out;
}

std::string tune_markdown(const Model& model, const TuneResult& r, const TuneReportContext& x) {
  const CandidateRecord& best = best_of(r);
  const CandidateRecord& spec = r.candidates.front();
  std::string out = fmt::format("# pcdgen tune: {} ({})\n\n", model.system, controllers_title(r));
  const std::string objective =
      r.joint() ? fmt::format(
                      "the larger of the {} controllers' p{:g} of t_stop, each relative to its unit, the spec "
                      "setting's own ({}), over {} runs",
                      r.comparisons.size(), 100 * x.quantile,
                      [&] {
                        std::string units;
                        for (const ControllerComparison& k : r.comparisons)
                          units += fmt::format("{}{} {:.4g} s", units.empty() ? "" : ", ",
                                               controller_title(k.controller), k.spec_quantile);
                        return units;
                      }(),
                      x.runs)
                : fmt::format("p{:g} of t_stop over {} runs", 100 * x.quantile, x.runs);
  out += fmt::format(
      "Objective: {} (seeds 1 … {}; a run that did not stop counts as t_final = {:g} s). "
      "{} candidates ({} global, {} local; global stage: {}; local stage: {}){}. Seed {}.\n\n",
      objective, x.runs, spec.controllers.front().rollouts.t_final, r.candidates.size(), r.run.global_evaluations,
      r.run.local_evaluations, r.run.global_result, r.run.local_result.empty() ? "not run" : r.run.local_result,
      r.run.budget_exhausted ? "; stopped by the time budget" : "", x.seed);
  if (!x.preamble.empty()) out += x.preamble + "\n";
  out += "## Settings\n\n| gain | box | spec | tuned |\n|---|---|---|---|\n";
  for (std::size_t i = 0; i < r.space.size(); ++i) {
    const TuneCoordinate& k = r.space.coordinates[i];
    const std::string unit = k.kind == CoordinateKind::diagonal_gain ? " × spec"
                             : k.kind == CoordinateKind::delta_m     ? " × D"
                                                                     : "";
    const std::string name = r.joint() && k.owner.empty() ? k.name + " (shared)" : k.name;
    out += fmt::format("| {} | [{:.4g}, {:.4g}]{} | {} | {} |\n", name, k.lower, k.upper, unit,
                       spec_form(k, spec, spec.values[i]), spec_form(k, best, best.values[i]));
  }
  for (std::size_t i = 0; i < r.comparisons.size(); ++i) {
    const Certification& bc = best.controllers[i].settings.certification;
    const Certification& sc = spec.controllers[i].settings.certification;
    const std::string who = r.joint() ? controller_title(r.comparisons[i].controller) + " " : "";
    out += fmt::format("| {}stop level ϕs ≤ | (scaled with ϕs) | {:.6g} | {:.6g} |\n", who, sc.stop_phi, bc.stop_phi);
    if (r.comparisons[i].controller == "pbsc")
      out += fmt::format(
          "| {}δm / εv / εv*' (Th. 3) | D = {:.6g} | {:.4g} / {:.4g} / {:.4g} | {:.4g} / {:.4g} / {:.4g} |\n", who,
          bc.D, sc.delta_m, sc.eps_v, sc.eps_v_bound, bc.delta_m, bc.eps_v, bc.eps_v_bound);
  }
  out += "\n## Before and after\n\n";
  bool traction = false;
  for (const ControllerComparison& k : r.comparisons)
    traction = traction || k.spec_optimisation.traction || k.best_optimisation.traction;
  out += fmt::format(
      "| setting | sample | runs | stopped | p{:g} t_stop [s] | median [s] | worst [s] | peak \\|u\\| commanded | "
      "samples at a limit (worst run) |{}\n|---|---|---|---|---|---|---|---|---|{}\n",
      100 * x.quantile, traction ? " samples beyond traction (worst run) | peak \\|F\\|/μN |" : "",
      traction ? "---|---|" : "");
  auto row = [&](const std::string& who, const std::string& sample, const SampleSummary& s) {
    std::string line =
        fmt::format("| {} | {} | {} | {} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.2f}% |", who, sample, s.count,
                    s.stopped, s.quantile, s.median, s.worst, s.peak_u_cmd, 100 * s.limited_fraction);
    if (traction) line += fmt::format(" {:.2f}% | {:.3g} |", 100 * s.traction_fraction, s.traction_peak_ratio);
    return line + "\n";
  };
  for (const ControllerComparison& k : r.comparisons) {
    const std::string who = r.joint() ? controller_title(k.controller) + " " : "";
    out += row(who + "spec", "optimisation", k.spec_optimisation) +
           row(who + "tuned", "optimisation", k.best_optimisation);
    out += row(who + "spec", fmt::format("fresh (seeds {} …)", x.runs + 1), k.spec_validation);
    out += row(who + "tuned", fmt::format("fresh (seeds {} …)", x.runs + 1), k.best_validation);
  }
  std::string spec_breaks;
  for (const ControllerOutcome& o : spec.controllers)
    for (const ConstraintCheck& k : o.checks)
      if (!k.holds)
        spec_breaks += fmt::format("{}{}{} {:.4g} (limit {:.4g})", spec_breaks.empty() ? "" : ", ",
                                   r.joint() ? controller_title(o.controller) + " " : "", k.name, k.value, k.limit);
  out += spec_breaks.empty() ? "\nThe spec's setting meets every constraint on the optimisation sample.\n"
                             : "\nThe spec's setting BREAKS on the optimisation sample: " + spec_breaks +
                                   "; it is only the baseline, and the tuned setting may be slower than it.\n";
  for (const ControllerComparison& k : r.comparisons) {
    const std::string who = r.joint() ? controller_title(k.controller) + ": " : "";
    out += fmt::format("\n{}Limits: at most {:.4g}% of a run's samples at an actuator limit", who,
                       100 * k.limits.max_limited_fraction);
    if (traction)
      out += fmt::format("; at most {:.4g}% beyond traction ({})", 100 * k.limits.max_traction_fraction,
                         x.command.find("--max-traction-fraction") == std::string::npos ? "the spec's own level"
                                                                                        : "--max-traction-fraction");
    out += ".\n";
  }
  for (const ControllerComparison& k : r.comparisons) {
    out += fmt::format("\n{}Constraints of the tuned setting on the fresh sample: ",
                       r.joint() ? controller_title(k.controller) + ": " : "");
    for (const ConstraintCheck& h : k.best_validation_checks)
      out += fmt::format("{} {:.4g} (limit {:.4g}) {}; ", h.name, h.value, h.limit, h.holds ? "holds" : "FAILS");
    out += "\n";
  }
  out += "\n## History\n\n";
  if (!x.plot_name.empty()) out += fmt::format("![objective history]({})\n\n", x.plot_name);
  std::string quantile_columns, quantile_rule;
  if (r.joint())
    for (const ControllerComparison& k : r.comparisons)
      quantile_columns += fmt::format(" {} p{:g} [s] |", controller_title(k.controller), 100 * x.quantile),
          quantile_rule += "---|";
  out += fmt::format("| candidate | stage | objective{} | feasible | binding |{}{}\n|---|---|---|---|---|{}{}\n",
                     r.joint() ? " (relative)" : " [s]", quantile_columns,
                     traction ? " beyond traction (worst run) | peak \\|F\\|/μN |" : "", quantile_rule,
                     traction ? "---|---|" : "");
  for (const CandidateRecord& c : r.candidates) {
    std::string binding;
    for (const ControllerOutcome& o : c.controllers) {
      for (const ConstraintCheck& k : o.checks)
        if (!k.holds) binding += (binding.empty() ? "" : ", ") + (r.joint() ? o.controller + " " : "") + k.name;
      if (!o.settings.certification.available)
        binding += (binding.empty() ? "" : ", ") + ("not certified: " + o.settings.certification.reason);
    }
    out += fmt::format("| {} | {} | {:.4g} | {} | {} |", c.index, c.stage, c.objective, c.feasible ? "yes" : "no",
                       binding.empty() ? "-" : binding);
    if (r.joint())
      for (const ControllerOutcome& o : c.controllers) out += fmt::format(" {:.4g} |", o.quantile_t_stop);
    if (traction) {
      SampleSummary t;
      bool any = false;
      for (const ControllerOutcome& o : c.controllers) {
        if (o.rollouts.runs.empty()) continue;
        const SampleSummary s = summarise(o.rollouts, x.quantile);
        any = true;
        t.traction_fraction = std::max(t.traction_fraction, s.traction_fraction);
        t.traction_peak_ratio = std::max(t.traction_peak_ratio, s.traction_peak_ratio);
      }
      out += !any ? " - | - |" : fmt::format(" {:.2f}% | {:.3g} |", 100 * t.traction_fraction, t.traction_peak_ratio);
    }
    out += "\n";
  }
  return out;
}

nlohmann::json tune_log(const Model& model, const TuneResult& r, const TuneReportContext& x) {
  nlohmann::json coordinates = nlohmann::json::array();
  for (const TuneCoordinate& k : r.space.coordinates)
    coordinates.push_back({{"name", k.name},
                           {"gain", k.gain},
                           {"owner", k.owner},
                           {"lower", k.lower},
                           {"upper", k.upper},
                           {"spec", k.spec},
                           {"logarithmic", k.logarithmic},
                           {"scales_potential", k.scales_potential},
                           {"entries", k.entries}});
  // One controller: its part of each candidate at the candidate's top level (as before joint
  // tuning); joint: a "controllers" list of both.
  nlohmann::json candidates = nlohmann::json::array();
  for (const CandidateRecord& c : r.candidates) {
    nlohmann::json j = {{"index", c.index},         {"stage", c.stage},       {"values", c.values},
                        {"objective", c.objective}, {"feasible", c.feasible}, {"in_box", c.in_box}};
    if (r.joint()) {
      j["controllers"] = nlohmann::json::array();
      for (const ControllerOutcome& o : c.controllers) j["controllers"].push_back(outcome_json(o));
    } else {
      nlohmann::json o = outcome_json(c.controllers.front());
      o.erase("controller");
      o.erase("feasible");
      j.update(o);
    }
    candidates.push_back(j);
  }
  auto comparison_json = [](const ControllerComparison& k) {
    return nlohmann::json{
        {"limits",
         {{"max_limited_fraction", k.limits.max_limited_fraction},
          {"max_traction_fraction", k.limits.max_traction_fraction}}},
        {"spec_quantile_t_stop", k.spec_quantile},
        {"optimisation", {{"spec", summary_json(k.spec_optimisation)}, {"best", summary_json(k.best_optimisation)}}},
        {"validation", {{"spec", summary_json(k.spec_validation)}, {"best", summary_json(k.best_validation)}}}};
  };
  nlohmann::json out = {{"system", model.system},
                        {"controller", x.controller},
                        {"quantile", x.quantile},
                        {"runs", x.runs},
                        {"validation_runs", x.validation_runs},
                        {"seed", x.seed},
                        {"coordinates", coordinates},
                        {"candidates", candidates},
                        {"best", r.best}};
  if (r.joint()) {
    out["comparisons"] = nlohmann::json::object();
    for (const ControllerComparison& k : r.comparisons) out["comparisons"][k.controller] = comparison_json(k);
  } else {
    out.update(comparison_json(r.comparisons.front()));
  }
  if (!x.extra.is_null()) out["switching_sets"] = x.extra;
  return out;
}

std::string tune_history_data(const TuneResult& r) {
  std::string out = "candidate objective best\n";
  double best = HUGE_VAL;
  for (const CandidateRecord& c : r.candidates) {
    if (c.feasible) best = std::min(best, c.objective);
    out += fmt::format("{} {} {}\n", c.index, c.feasible ? fmt::format("{:.10g}", c.objective) : "NaN",
                       std::isfinite(best) ? fmt::format("{:.10g}", best) : "NaN");
  }
  return out;
}

std::string tune_history_script() {
  return "set terminal pngcairo size 900,500 font ',11'\nset output ARG2\nset termoption noenhanced\n"
         "set title ARG3\nset grid\nset key autotitle columnhead\nset xlabel 'candidate'\n"
         "set ylabel 'quantile of t_stop [s]'\n"
         "plot ARG1 using 1:2 with points pt 7 ps 0.8 title 'feasible candidate', "
         "ARG1 using 1:3 with steps lw 2 title 'best so far'\n";
}

}  // namespace pcdgen
