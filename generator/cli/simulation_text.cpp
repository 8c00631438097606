#include "cli/simulation_text.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "io/text.hpp"

namespace pcdgen::cli {

std::string spread_text(const nlohmann::json& summary, const std::vector<std::string>& all) {
  const double spread = summary.value("parameter_spread", 0.0);
  if (!(spread > 0)) return "";
  std::vector<std::string> perturbed, kept;
  for (const auto& name : summary["spread_parameters"]) perturbed.push_back(name.get<std::string>());
  for (const std::string& name : all)
    if (std::find(perturbed.begin(), perturbed.end(), name) == perturbed.end()) kept.push_back(name);
  return fmt::format("parameter spread ±{:.4g}: perturbed {}; kept nominal (spread: false) {}\n", spread,
                     perturbed.empty() ? "none" : joined(perturbed), kept.empty() ? "none" : joined(kept));
}

std::string controller_title(const std::string& controller) {
  if (controller == "pbvc") return "PBVC";
  if (controller == "pbsc") return "PBSC";
  if (controller == "adaptive-pbvc") return "adaptive PBVC (Sec. IV-D)";
  if (controller == "robust-pbsc") return "robust PBSC (Sec. IV-D)";
  return "cancellation baseline (eq. 32)";
}

std::string pbsc_unfinished_text(const nlohmann::json& s) {
  const nlohmann::json& f = s["pbsc_final"];
  const nlohmann::json& b = s["pbsc_thresholds"];
  const auto num = [](const nlohmann::json& v) { return v.is_number() ? fmt::format("{:.4g}", v.get<double>()) : "-"; };
  std::vector<std::string> why;
  if (!f["outside_level_set"].get<bool>()) {
    why.push_back(fmt::format("ϕs = {} is within the stop level {}, but κs = {} has not fallen to the stop's κ",
                              num(f["phi_s"]), num(s["stop_phi"]), num(f["kappa_s"])));
  } else {
    if (!f["slow"].get<bool>()) why.push_back(fmt::format("‖ṡ‖ = {} > εv = {}", num(f["speed"]), num(b["eps_v"])));
    if (b["settle"].get<bool>() && !f["settled"].get<bool>())
      why.push_back(fmt::format("r not settled: |r − rσ| = {} (εr = {}), |ṙ| = {} (εṙ = {})", num(f["r_error"]),
                                num(b["eps_r"]), num(f["r_rate"]), num(b["eps_dr"])));
    if (!f["in_strip"].get<bool>())
      why.push_back(fmt::format("dist(s, G_σ) = {} > δm = {}", num(f["distance"]), num(b["delta_m"])));
    if (!f["separated"].get<bool>())
      why.push_back(fmt::format("no other manifold's strip is D − 2δm = {} away (the farthest: {})",
                                num(b["separation"]), num(f["target_strip_distance"])));
  }
  return fmt::format("PBSC had not stopped at t = {} s (σ = {}, ϕs = {}): {}", num(f["t"]), f["from"].get<int>(),
                     num(f["phi_s"]),
                     why.empty() ? std::string("every condition held at the last sample") : joined(why, "; "));
}

std::string monte_carlo_clearance_text(const nlohmann::json& study) {
  if (!study.contains("clearance") || !study["clearance"].is_object()) return "";
  const nlohmann::json& c = study["clearance"];
  const std::string least = c["least"].is_number()   ? fmt::format("{:.4g} m", c["least"].get<double>())
                            : c["least"].is_string() ? "not finite"
                                                     : "none";
  std::string text = fmt::format("clearance: least {} over all runs; {} run(s) touched an obstacle or a robot", least,
                                 c["runs_not_clear"].get<int>());
  if (const int clipped = c.value("runs_not_clear_clipped_approach", 0); c["runs_not_clear"].get<int>() > 0)
    text += fmt::format(" ({} of them with an input at its limit on the approach to the contact)", clipped);
  if (const int redrawn = c["starts_redrawn"].get<int>(); redrawn > 0)
    text += fmt::format("; {} start(s) drawn again to be clear", redrawn);
  if (const int none = c["runs_without_a_clear_start"].get<int>(); none > 0)
    text += fmt::format("; {} run(s) found no clear start in the box and count as failures", none);
  if (const long refused = c.value("switch_refused_candidates", 0L); refused > 0)
    text += fmt::format("; the PBSC's obstacle rule passed over {} manifold(s) in {} run(s), {} fallback switch(es)",
                        refused, c["runs_with_refused_switches"].get<int>(), c["switch_fallbacks"].get<long>());
  return text + "\n";
}

}  // namespace pcdgen::cli
