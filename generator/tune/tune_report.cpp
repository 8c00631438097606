#include "tune/tune_report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "spec/diagnostic.hpp"

namespace pcdgen {

namespace {

std::string controller_title(const std::string& c) { return c == "pbvc" ? "PBVC" : "PBSC"; }
std::string g(double v) { return fmt::format("{:.10g}", v); }

const CandidateRecord& best_of(const TuneResult& r) { return r.candidates[static_cast<std::size_t>(r.best)]; }

// The candidate's values by the names the spec uses: scalar gains, bs/kp/kd entries, δm.
std::vector<std::pair<std::string, std::string>> named_values(const TuneResult& r, const CandidateRecord& c) {
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = 0; i < r.space.size(); ++i) {
    const TuneCoordinate& k = r.space.coordinates[i];
    if (k.kind == CoordinateKind::scalar_gain) out.emplace_back(k.name, g(c.values[i]));
    if (k.kind == CoordinateKind::delta_m) out.emplace_back("delta_m", g(c.settings.certification.delta_m));
    if (k.kind == CoordinateKind::diagonal_gain) {
      std::string list;
      for (double e : k.entries) list += (list.empty() ? "" : ", ") + g(c.values[i] * e);
      out.emplace_back(k.name, "[" + list + "]");
    }
  }
  return out;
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

}  // namespace

std::string tune_fragment(const Model& model, const TuneResult& r, const TuneReportContext& x) {
  const CandidateRecord& best = best_of(r);
  const Certification& c = best.settings.certification;
  std::string out = fmt::format(
      "# pcdgen tune for {} ({}), {}: merge into the spec.\n# p{:g} of t_stop over {} runs: {:.4g} s (spec's "
      "setting: {:.4g} s); on {} fresh runs: {:.4g} s (spec's: {:.4g} s).\n# Tuned by: pcdgen tune {} {}\n",
      model.system, escape_control(model.file), controller_title(x.controller), 100 * x.quantile, x.runs,
      best.quantile_t_stop, r.candidates.front().quantile_t_stop, x.validation_runs, r.best_validation.quantile,
      r.spec_validation.quantile, escape_control(model.file), escape_control(x.command));
  std::string scalars, lists, delta_m;
  for (const auto& [name, value] : named_values(r, best)) {
    if (name == "delta_m")
      delta_m = value;
    else if (!value.empty() && value.front() == '[')
      lists += fmt::format("    {}: {}\n", name, value);
    else
      scalars += fmt::format("      {}: {}\n", name, value);
  }
  out += "control:\n";
  if (!lists.empty())
    out += "  # bs, kp and kd are shared by both controllers (no per-controller form).\n  gains:\n" + lists;
  out += fmt::format("  {}:\n", x.controller);
  if (!scalars.empty()) out += "    gains:\n" + scalars;
  out += fmt::format("    # The stop level scaled with ϕs (×{:.6g}): the same certified set as the spec's.\n",
                     c.potential_scale);
  // All 17 digits: rounded to fewer, the level could certify a set larger than the spec's.
  out += fmt::format("    stop: {{phi: {:.17g}}}\n", c.stop_phi);
  if (!delta_m.empty()) out += fmt::format("    delta_m: {}\n", delta_m);
  return out;
}

std::string tune_markdown(const Model& model, const TuneResult& r, const TuneReportContext& x) {
  const CandidateRecord& best = best_of(r);
  const CandidateRecord& spec = r.candidates.front();
  std::string out = fmt::format("# pcdgen tune: {} ({})\n\n", model.system, controller_title(x.controller));
  out += fmt::format(
      "Objective: p{:g} of t_stop over {} runs (seeds 1 … {}; a run that did not stop counts as t_final = {:g} s). "
      "{} candidates ({} global, {} local; global stage: {}; local stage: {}){}. Seed {}.\n\n",
      100 * x.quantile, x.runs, x.runs, spec.rollouts.t_final, r.candidates.size(), r.run.global_evaluations,
      r.run.local_evaluations, r.run.global_result, r.run.local_result.empty() ? "not run" : r.run.local_result,
      r.run.budget_exhausted ? "; stopped by the time budget" : "", x.seed);
  out += "## Settings\n\n| gain | box | spec | tuned |\n|---|---|---|---|\n";
  const auto spec_values = named_values(r, spec), best_values = named_values(r, best);
  for (std::size_t i = 0; i < r.space.size(); ++i) {
    const TuneCoordinate& k = r.space.coordinates[i];
    const std::string unit = k.kind == CoordinateKind::diagonal_gain ? " × spec"
                             : k.kind == CoordinateKind::delta_m     ? " × D"
                                                                     : "";
    out += fmt::format("| {} | [{:.4g}, {:.4g}]{} | {} | {} |\n", k.name, k.lower, k.upper, unit, spec_values[i].second,
                       best_values[i].second);
  }
  const Certification& bc = best.settings.certification;
  const Certification& sc = spec.settings.certification;
  out += fmt::format("| stop level ϕs ≤ | (scaled with ϕs) | {:.6g} | {:.6g} |\n", sc.stop_phi, bc.stop_phi);
  if (x.controller == "pbsc")
    out +=
        fmt::format("| δm / εv / εv*' (Th. 3) | D = {:.6g} | {:.4g} / {:.4g} / {:.4g} | {:.4g} / {:.4g} / {:.4g} |\n",
                    bc.D, sc.delta_m, sc.eps_v, sc.eps_v_bound, bc.delta_m, bc.eps_v, bc.eps_v_bound);
  out += "\n## Before and after\n\n";
  const bool traction = r.spec_optimisation.traction || r.best_optimisation.traction;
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
  out += row("spec", "optimisation", r.spec_optimisation) + row("tuned", "optimisation", r.best_optimisation);
  out += row("spec", fmt::format("fresh (seeds {} …)", x.runs + 1), r.spec_validation);
  out += row("tuned", fmt::format("fresh (seeds {} …)", x.runs + 1), r.best_validation);
  std::string spec_breaks;
  for (const ConstraintCheck& k : spec.checks)
    if (!k.holds)
      spec_breaks +=
          fmt::format("{}{} {:.4g} (limit {:.4g})", spec_breaks.empty() ? "" : ", ", k.name, k.value, k.limit);
  out += spec_breaks.empty() ? "\nThe spec's setting meets every constraint on the optimisation sample.\n"
                             : "\nThe spec's setting BREAKS on the optimisation sample: " + spec_breaks +
                                   "; it is only the baseline, and the tuned setting may be slower than it.\n";
  out += fmt::format("\nLimits: at most {:.4g}% of a run's samples at an actuator limit",
                     100 * r.limits.max_limited_fraction);
  if (traction)
    out += fmt::format("; at most {:.4g}% beyond traction ({})", 100 * r.limits.max_traction_fraction,
                       x.command.find("--max-traction-fraction") == std::string::npos ? "the spec's own level"
                                                                                      : "--max-traction-fraction");
  out += ".\n";
  out += "\nConstraints of the tuned setting on the fresh sample: ";
  for (const ConstraintCheck& k : r.best_validation_checks)
    out += fmt::format("{} {:.4g} (limit {:.4g}) {}; ", k.name, k.value, k.limit, k.holds ? "holds" : "FAILS");
  out += "\n\n## History\n\n";
  if (!x.plot_name.empty()) out += fmt::format("![objective history]({})\n\n", x.plot_name);
  out += fmt::format("| candidate | stage | objective [s] | feasible | binding |{}\n|---|---|---|---|---|{}\n",
                     traction ? " beyond traction (worst run) | peak \\|F\\|/μN |" : "", traction ? "---|---|" : "");
  for (const CandidateRecord& c : r.candidates) {
    std::string binding;
    for (const ConstraintCheck& k : c.checks)
      if (!k.holds) binding += (binding.empty() ? "" : ", ") + k.name;
    if (!c.settings.certification.available) binding = "not certified: " + c.settings.certification.reason;
    out += fmt::format("| {} | {} | {:.4g} | {} | {} |", c.index, c.stage, c.objective, c.feasible ? "yes" : "no",
                       binding.empty() ? "-" : binding);
    if (traction) {
      const SampleSummary t = summarise(c.rollouts, x.quantile);
      out += c.rollouts.runs.empty()
                 ? " - | - |"
                 : fmt::format(" {:.2f}% | {:.3g} |", 100 * t.traction_fraction, t.traction_peak_ratio);
    }
    out += "\n";
  }
  return out;
}

nlohmann::json tune_log(const Model& model, const TuneResult& r, const TuneReportContext& x) {
  nlohmann::json coordinates = nlohmann::json::array();
  for (const TuneCoordinate& k : r.space.coordinates)
    coordinates.push_back({{"name", k.name},
                           {"lower", k.lower},
                           {"upper", k.upper},
                           {"spec", k.spec},
                           {"logarithmic", k.logarithmic},
                           {"scales_potential", k.scales_potential},
                           {"entries", k.entries}});
  nlohmann::json candidates = nlohmann::json::array();
  for (const CandidateRecord& c : r.candidates) {
    const Certification& k = c.settings.certification;
    nlohmann::json checks = nlohmann::json::array();
    for (const ConstraintCheck& h : c.checks)
      checks.push_back({{"name", h.name}, {"value", h.value}, {"limit", h.limit}, {"holds", h.holds}});
    nlohmann::json runs = nlohmann::json::array();
    for (const RunOutcome& o : c.rollouts.runs)
      runs.push_back({{"seed", o.seed},
                      {"stopped", o.stopped},
                      {"t_stop", o.t_stop},
                      {"peak_u_cmd", o.peak_u_cmd},
                      {"limited_fraction", o.limited_fraction},
                      {"phi_s_final", o.phi_s_final},
                      {"traction", o.traction ? nlohmann::json{{"exceeded_fraction", o.traction_fraction},
                                                               {"peak_ratio", ratio_json(o.traction_peak_ratio)}}
                                              : nlohmann::json(nullptr)}});
    candidates.push_back({{"index", c.index},
                          {"stage", c.stage},
                          {"values", c.values},
                          {"objective", c.objective},
                          {"quantile_t_stop", c.quantile_t_stop},
                          {"feasible", c.feasible},
                          {"in_box", c.in_box},
                          {"constraints", checks},
                          {"certification",
                           {{"available", k.available},
                            {"reason", k.reason},
                            {"potential_scale", k.potential_scale},
                            {"stop_phi", k.stop_phi},
                            {"spec_stop_phi", k.spec_stop_phi},
                            {"simulator_stop_phi", c.rollouts.stop_phi},
                            {"D", k.D},
                            {"delta_m", k.delta_m},
                            {"separation", k.separation},
                            {"eps_v", k.eps_v},
                            {"eps_v_bound", k.eps_v_bound},
                            {"bs_min", k.bs_min},
                            {"hs_gain", k.hs_gain},
                            {"basis_stretch", k.basis_stretch}}},
                          {"t_final", c.rollouts.t_final},
                          {"runs", runs}});
  }
  return {{"system", model.system},
          {"controller", x.controller},
          {"quantile", x.quantile},
          {"runs", x.runs},
          {"validation_runs", x.validation_runs},
          {"seed", x.seed},
          {"limits",
           {{"max_limited_fraction", r.limits.max_limited_fraction},
            {"max_traction_fraction", r.limits.max_traction_fraction}}},
          {"coordinates", coordinates},
          {"candidates", candidates},
          {"best", r.best},
          {"optimisation", {{"spec", summary_json(r.spec_optimisation)}, {"best", summary_json(r.best_optimisation)}}},
          {"validation", {{"spec", summary_json(r.spec_validation)}, {"best", summary_json(r.best_validation)}}}};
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
