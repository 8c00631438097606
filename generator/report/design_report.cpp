#include "report/design_report.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "report/expression_format.hpp"
#include "spec/diagnostic.hpp"

namespace pcdgen {
namespace {

using nlohmann::json;

std::string point_text(const Model& model, const Eigen::VectorXd& r) {
  std::string out;
  for (unsigned i = 0; i < model.nr() && i < 8; ++i)
    out += fmt::format("{}{} = {:.6g}", i ? ", " : "", model.r[i].name, r(i));
  if (model.nr() > 8) out += ", ...";
  return out;
}

std::string set_text(const Model& model, const std::vector<Eigen::VectorXd>& set) {
  std::string out;
  for (std::size_t k = 0; k < set.size(); ++k) out += (k ? "; " : "") + point_text(model, set[k]);
  return out;
}

std::string log_det_text(double v) { return v <= -1e299 ? "−∞ (singular)" : fmt::format("{:.6g}", v); }

std::string solver_text(const SolverSummary& s) {
  return fmt::format("Ipopt: {} of {} starts converged, {} iterations in all.", s.converged, s.starts, s.iterations);
}

std::string separation_row(const Model& model, const SeparationDistance& s) {
  if (!s.evaluated) return fmt::format("| {} | not evaluated: {} | | | | |\n", s.of, s.reason);
  std::string strips = s.delta_m >= 0 ? fmt::format("{:.4g} with δm = {:.4g} ({})", s.strip_separation, s.delta_m,
                                                    s.strip_separation > 0 ? "separated" : "**overlap**")
                                      : "no δm in the spec";
  std::string eps = s.eps_v_delta_m == std::max(0.0, s.delta_m)
                        ? fmt::format("εv < {:.4g}", s.eps_v_bound)
                        : fmt::format("εv < {:.4g} with δm = D/4 = {:.4g}", s.eps_v_bound, s.eps_v_delta_m);
  if (s.eps_v >= 0)
    eps += fmt::format("; spec εv = {:.4g}{}", s.eps_v,
                       s.eps_v < s.eps_v_bound ? ""
                                               : " (**above the heuristic threshold**: allowed, but even Lemma 2's "
                                                 "argument for the decrease of ϕs at switches then fails)");
  std::string witness;
  for (Eigen::Index i = 0; i < s.witness.size() && i < 6; ++i)
    witness += fmt::format("{}{} = {:.4g}", i ? ", " : "", model.s[i].name, s.witness(i));
  if (s.meets_at_critical_point) {
    std::string at;
    for (Eigen::Index i = 0; i < s.critical_point.size() && i < 6; ++i)
      at += fmt::format("{}{} = {:.4g}", i ? ", " : "", model.s[i].name, s.critical_point(i));
    return fmt::format(
        "| {} | **0**: every G_σ passes through the {} at {} (ϕs = {:.4g}, inside the band); Ipopt's local estimate "
        "near s_d is {:.4g}, which the generated thresholds use | G{} at {} | {} | {} |\n",
        s.of, s.critical_kind, at, s.critical_phi, s.D, s.sigma, witness, strips, eps);
  }
  return fmt::format("| {} | {:.4g} | G{} at {} | {} | {} |\n", s.of, s.D, s.sigma, witness, strips, eps);
}

json solver_json(const SolverSummary& s) {
  return {{"starts", s.starts}, {"converged", s.converged}, {"iterations", s.iterations}, {"status", s.status}};
}

json points_json(const Model& model, const std::vector<Eigen::VectorXd>& set) {
  json out = json::array();
  for (const auto& r : set) {
    json p = json::object();
    for (unsigned i = 0; i < model.nr(); ++i) p[model.r[i].name] = r(i);
    out.push_back(p);
  }
  return out;
}

json log_det_json(double v) { return v <= -1e299 ? json(nullptr) : json(v); }

// The critical point of ϕs that puts the band's true minimum at 0 (design.hpp), or null.
json critical_meeting_json(const Model& model, const SeparationDistance& s) {
  if (!s.meets_at_critical_point) return nullptr;
  json at = json::object();
  for (unsigned i = 0; i < model.ns(); ++i) at[model.s[i].name] = s.critical_point(i);
  return {{"s", at}, {"phi_s", s.critical_phi}, {"kind", s.critical_kind}};
}

json separation_json(const Model& model, const SeparationDistance& s) {
  if (!s.evaluated) return {{"evaluated", false}, {"reason", s.reason}};
  json witness = json::object();
  for (unsigned i = 0; i < model.ns(); ++i) witness[model.s[i].name] = s.witness(i);
  return {{"evaluated", true},
          {"D", s.D},
          {"delta_o", s.delta_o},
          {"phi_max", s.phi_max},
          {"sigma", s.sigma},
          {"witness", witness},
          {"delta_m", s.delta_m >= 0 ? json(s.delta_m) : json(nullptr)},
          {"strip_separation", s.strip_separation},
          {"eps_v_bound", s.eps_v_bound},
          {"eps_v_delta_m", s.eps_v_delta_m},
          {"eps_v", s.eps_v >= 0 ? json(s.eps_v) : json(nullptr)},
          {"bs_min", s.bs_min},
          {"Hs_max", s.hs_max},
          {"solver", solver_json(s.solver)},
          {"meets_at_critical_point", critical_meeting_json(model, s)}};
}

}  // namespace

std::string design_markdown(const Model& model, const Design& design) {
  std::string md = "## Suggested design (Theorem 4, by Ipopt)\n\n";
  const SwitchingDesign& w = design.switching;
  md += "### PBSC switching set (D-optimal: maximise log det of Σ K Ds(r_σ) Ds(r_σ)ᵀ K on range K)\n\n";
  if (!w.evaluated) {
    md += "Not designed: " + w.reason + ".\n\n";
  } else {
    md +=
        "| set | configurations r_σ | log det G | margin λ_min(G) | G_σ meet only at s_d (28) |\n"
        "|---|---|---|---|---|\n";
    if (w.hand_given)
      md +=
          fmt::format("| spec (hand-chosen) | {} | {} | {:.6g} | {} |\n", set_text(model, spec_switching_points(model)),
                      log_det_text(w.hand_log_det), w.hand_margin, verdict_mark(w.hand_margin > 0));
    md += fmt::format("| design | {} | {} | {:.6g} | {} |\n\n", set_text(model, w.points), log_det_text(w.log_det),
                      w.margin, verdict_mark(w.separated));
    md += fmt::format("On {} directions of S. {}", w.dimension, solver_text(w.solver));
    if (w.hand_given && std::abs(w.log_det - w.hand_log_det) <= 1e-9 * std::max(1.0, std::abs(w.log_det)))
      md += " The spec's set is already D-optimal.";
    if (w.hand_given && w.margin < w.hand_margin * (1 - 1e-9))
      md += " D-optimality maximises the volume, not λ_min: here the hand-chosen set has the larger margin.";
    md += "\n\n";
  }
  md += "### Separation of the switching manifolds (Theorem 3, eq. 28; Lemma 2)\n\n";
  const SeparationDistance& a = design.separation_spec.evaluated ? design.separation_spec : design.separation_design;
  if (a.evaluated)
    md += fmt::format(
        "D = min over s on G_σ with δo = {:.4g} ≤ ϕs(s) ≤ ϕs(s0) = {:.4g} of max over σ' ≠ σ of "
        "dist(s, G_σ'): the distance the robot must travel after a switch. Ipopt's smallest local "
        "minimum over its starts (an estimate from above, not a certificate).\n\n",
        a.delta_o, a.phi_max);
  md +=
      "| set | D | attained | strips: D − 2δm | heuristic threshold of Lemma 2's argument: εv < 2σ(bs)(D − 2δm)/(c̄ λ̄), "
      "c̄ and λ̄ certified over the bounds |\n|---|---|---|---|---|\n";
  md += separation_row(model, design.separation_spec);
  md += separation_row(model, design.separation_design) + "\n";
  if (design.separation_spec.meets_at_critical_point || design.separation_design.meets_at_critical_point)
    md +=
        "**(28) fails on the start's level set.** A critical point of ϕs (∇ϕs = 0) lies on every switching manifold, "
        "so their separation over the band is 0 and Theorem 3's guarantee does not cover this spec from s0. The "
        "generated PBSC keeps the thresholds of Ipopt's local estimate near s_d: a practice setting, not the "
        "theorem's (docs/obstacles.md, \"Theorem 3 with obstacles\").\n\n";
  const ProfileDesign& p = design.profile;
  md += "### PBVC profile gains (D-optimal over the window, condition 23)\n\n";
  if (!p.evaluated) {
    md += "Not designed: " + p.reason + ".\n\n";
  } else {
    std::string head = "| gains |", rule = "|---|", spec_row = "| spec (hand-chosen) |", design_row = "| design |";
    for (std::size_t j = 0; j < p.names.size(); ++j) {
      head += fmt::format(" {} ∈ [{:.4g}, {:.4g}] |", p.names[j], p.lower[j], p.upper[j]);
      rule += "---|";
      spec_row += fmt::format(" {:.6g} |", p.hand_values[j]);
      design_row += fmt::format(" {:.6g} |", p.values[j]);
    }
    md += head + " log det Ḡ | margin λ_min(Ḡ) |\n" + rule + "---|---|\n";
    md += spec_row + fmt::format(" {} | {:.6g} |\n", log_det_text(p.hand_log_det), p.hand_margin);
    md += design_row + fmt::format(" {} | {:.6g} |\n\n", log_det_text(p.log_det), p.margin);
    md += fmt::format(
        "Averaged over a {:.4g} s window; the profile stays inside the shape bounds. Condition (23) {}. {}\n\n",
        p.window, p.excited ? "holds" : "**fails**", solver_text(p.solver));
  }
  return md;
}

json design_json(const Model& model, const Design& design) {
  json out;
  const SwitchingDesign& w = design.switching;
  if (!w.evaluated) {
    out["switching_set"] = {{"evaluated", false}, {"reason", w.reason}};
  } else {
    out["switching_set"] = {{"evaluated", true},
                            {"points", points_json(model, w.points)},
                            {"log_det", log_det_json(w.log_det)},
                            {"margin", w.margin},
                            {"separated", w.separated},
                            {"dimension", w.dimension},
                            {"solver", solver_json(w.solver)}};
    // Every distinct local optimum, best first: the candidate sets of `tune --switching-candidates`.
    json candidates = json::array();
    for (std::size_t i = 0; i < w.candidates.size(); ++i)
      candidates.push_back(
          {{"points", points_json(model, w.candidates[i])}, {"log_det", log_det_json(w.candidate_log_dets[i])}});
    out["switching_set"]["candidates"] = candidates;
    if (w.hand_given)
      out["switching_set"]["spec"] = {{"points", points_json(model, spec_switching_points(model))},
                                      {"log_det", log_det_json(w.hand_log_det)},
                                      {"margin", w.hand_margin}};
  }
  out["separation"] = {{"spec", separation_json(model, design.separation_spec)},
                       {"design", separation_json(model, design.separation_design)}};
  const ProfileDesign& p = design.profile;
  if (!p.evaluated) {
    out["profile"] = {{"evaluated", false}, {"reason", p.reason}};
  } else {
    json gains = json::object(), spec = json::object();
    for (std::size_t j = 0; j < p.names.size(); ++j) {
      gains[p.names[j]] = {{"value", p.values[j]}, {"lower", p.lower[j]}, {"upper", p.upper[j]}};
      spec[p.names[j]] = p.hand_values[j];
    }
    out["profile"] = {{"evaluated", true},
                      {"gains", gains},
                      {"window", p.window},
                      {"log_det", log_det_json(p.log_det)},
                      {"margin", p.margin},
                      {"excited", p.excited},
                      {"spec", {{"gains", spec}, {"log_det", log_det_json(p.hand_log_det)}, {"margin", p.hand_margin}}},
                      {"solver", solver_json(p.solver)}};
  }
  return out;
}

std::string design_fragment(const Model& model, const Design& design) {
  // The path is escaped: a line break in it would end the comment and add YAML to the fragment.
  std::string out =
      fmt::format("# pcdgen design for {} ({}): merge into the spec.\n", model.system, escape_control(model.file));
  const SwitchingDesign& w = design.switching;
  const ProfileDesign& p = design.profile;
  if (w.evaluated)
    out += fmt::format("# Switching set: margin {:.6g} (spec's set: {:.6g}).\n", w.margin, w.hand_margin);
  if (p.evaluated)
    out += fmt::format("# Profile gains: margin {:.6g} over {:.4g} s (spec's gains: {:.6g}).\n", p.margin, p.window,
                       p.hand_margin);
  out += "control:\n";
  if (p.evaluated) {
    out += "  gains:\n";
    for (std::size_t j = 0; j < p.names.size(); ++j) out += fmt::format("    {}: {:.10g}\n", p.names[j], p.values[j]);
  }
  if (w.evaluated) {
    out += "  pbsc:\n    switching:\n";
    for (const auto& r : w.points) {
      std::string items;
      for (unsigned i = 0; i < model.nr(); ++i)
        items += fmt::format("{}{}: {:.10g}", i ? ", " : "", model.r[i].name, r(i));
      out += "      - {" + items + "}\n";
    }
  }
  return out;
}

std::string designed_spec(const std::string& spec_text, const Model& model, const Design& design) {
  YAML::Node root = YAML::Load(spec_text);
  auto number = [](double v) { return fmt::format("{:.10g}", v); };
  if (design.switching.evaluated) {
    YAML::Node set(YAML::NodeType::Sequence);
    for (const auto& r : design.switching.points) {
      YAML::Node point(YAML::NodeType::Map);
      point.SetStyle(YAML::EmitterStyle::Flow);
      for (unsigned i = 0; i < model.nr(); ++i) point[model.r[i].name] = number(r(i));
      set.push_back(point);
    }
    root["control"]["pbsc"]["switching"] = set;
  }
  if (design.profile.evaluated)
    for (std::size_t j = 0; j < design.profile.names.size(); ++j)
      root["control"]["gains"][design.profile.names[j]] = number(design.profile.values[j]);
  YAML::Emitter out;
  out << root;
  std::string what;
  if (design.switching.evaluated)
    what += fmt::format("\n# - control.pbsc.switching: D-optimal, margin {:.6g} (the original's {:.6g})",
                        design.switching.margin, design.switching.hand_margin);
  if (design.profile.evaluated)
    what += fmt::format("\n# - control.gains of the profile: margin {:.6g} over {:.4g} s (the original's {:.6g})",
                        design.profile.margin, design.profile.window, design.profile.hand_margin);
  return fmt::format(
      "# {} with the design of `pcdgen design` put in:{}\n# Re-emitted by pcdgen: the original's comments "
      "are not kept.\n{}\n",
      escape_control(model.file), what, out.c_str());
}

}  // namespace pcdgen
