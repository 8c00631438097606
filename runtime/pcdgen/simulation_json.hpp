// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The simulator's JSON: the summary of one run and the result of a Monte Carlo study (keys in
// docs/cli.md). Written with nlohmann::ordered_json, so strings are escaped, keys keep their
// order, and a non-finite number (JSON has none) is written as null.
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pcdgen/monte_carlo.hpp"
#include "pcdgen/simulation.hpp"

namespace pcdgen {

using Json = nlohmann::ordered_json;

inline const char* fault_kind(unsigned fault) noexcept {
  switch (fault) {
    case status_non_finite:
      return "non-finite value";
    case status_singular_inertia:
      return "singular inertia";
    case status_diverged:
      return "divergence";
    case status_constraint_drift:
      return "constraint drift";
    default:
      return "none";
  }
}

inline bool fault_has_value(unsigned fault) noexcept {
  return fault == status_diverged || fault == status_constraint_drift;
}

inline Json time_or_null(double t) { return t >= 0 ? Json(t) : Json(nullptr); }

// Theorem 3, switch by switch: the values behind conditions 1)-3) and (28), and the practice check.
inline Json switch_json(const SwitchEvent& e) {
  return {{"t", e.t},
          {"from", e.from + 1},
          {"to", e.sigma + 1},
          {"phi_s", e.phi_s},
          {"kappa_s", e.kappa_s},
          {"outside_level_set", e.outside_level_set},
          {"distance", e.distance},
          {"in_strip", e.in_strip},
          {"speed", e.speed},
          {"slow", e.slow},
          {"target_strip_distance", e.target_distance},
          {"separated", e.separated},
          {"r_error", e.r_error},
          {"r_rate", e.r_rate},
          {"settled", e.settled},
          {"path_clearance", std::isfinite(e.path_clearance) ? Json(e.path_clearance) : Json(nullptr)},
          {"refused", e.refused},
          {"clear", e.clear}};
}

inline Json thresholds_json(const SwitchingThresholds& b) {
  return {{"delta_m", b.delta_m},
          {"eps_v", b.eps_v},
          {"eps_v_bound", b.eps_v_bound},
          {"eps_v_above_bound", b.eps_v_bound <= 0 ? Json(nullptr) : Json(b.eps_v >= b.eps_v_bound)},
          {"separation", b.separation},
          {"settle", b.settle},
          {"eps_r", b.eps_r},
          {"eps_dr", b.eps_dr}};
}

template <class Model>
Json summary_json(const SimulationSummary& s, const SimulationSettings& settings, const std::string& controller) {
  Json out;
  out["system"] = Model::name;
  out["controller"] = controller;
  out["spec_hash"] = Model::spec_hash;
  out["converged"] = s.converged;
  out["t_stop"] = time_or_null(s.t_stop);
  out["t_end"] = s.t_end;
  out["phi_s_final"] = s.phi_s_final;
  out["kappa_s_final"] = s.kappa_s_final;
  out["error_final"] = s.error_final;
  out["error_s_final"] = s.error_s_final;
  out["error_r_final"] = s.error_r_final;
  out["error_r_max"] = s.error_r_max;
  out["max_constraint_residual"] = s.max_constraint_residual;
  out["stop_phi"] = s.stop_phi;  // the stopping rule's level: ϕs ≤ stop_phi is the set it certifies
  // Sec. IV-D: the plant's inertial-parameter error, the controller's final θ̂ by parameter name
  // (the adaptive PBVC's estimate; the nominal values otherwise) and the robust PBSC's peak η‖ṙ‖.
  out["inertia_error"] = settings.robustness.inertia_error;
  Json theta = Json::object();
  for (std::size_t k = 0; k < s.theta_hat_final.size(); ++k)
    theta[Model::parameter_names[Model::uncertain_parameters[k]]] = s.theta_hat_final[k];
  out["theta_hat_final"] = theta;
  // Which parameters realism's spread perturbed (the spec's `spread: false` ones are left out),
  // and the values the plant had: a physical constant such as g is never silently changed.
  const double spread = settings.realism.enabled ? settings.realism.parameter_spread : 0.0;
  out["parameter_spread"] = spread;
  out["spread_parameters"] = spread_parameter_names<Model>(spread);
  Json plant = Json::object();
  for (std::size_t i = 0; i < s.plant_parameters.size(); ++i) plant[Model::parameter_names[i]] = s.plant_parameters[i];
  out["plant_parameters"] = s.plant_parameters.empty() ? Json(nullptr) : plant;
  out["peak_sliding"] = s.peak_sliding;
  out["status"] = status_text(s.status);
  out["status_time"] = time_or_null(s.status_time);
  if (s.fault == status_ok) {
    out["fault"] = nullptr;
  } else {
    Json f = {{"kind", fault_kind(s.fault)}, {"t", s.fault_time}, {"q", s.fault_q}, {"v", s.fault_v}};
    if (fault_has_value(s.fault)) f["value"] = s.fault_value, f["limit"] = s.fault_limit;
    out["fault"] = f;
  }
  Json times = Json::array(), phis = Json::array(), sigmas = Json::array(), switches = Json::array();
  for (int i = 0; i < s.switches.count; ++i) {
    times.push_back(s.switches.time[i]);
    phis.push_back(s.switches.phi_s[i]);
    sigmas.push_back(s.switches.sigma[i] + 1);
    switches.push_back(switch_json(s.switches.events[i]));
  }
  out["switching_times"] = times;
  out["switching_phi_s"] = phis;
  out["switching_sigma"] = sigmas;
  out["switches"] = switches;
  out["switch_blocked_samples"] = s.switch_blocked;
  out["switch_fallbacks"] = s.switch_fallbacks;
  out["switch_refused_candidates"] = s.switch_refused_candidates;
  out["pbsc_final"] = s.pbsc_unfinished ? switch_json(s.pbsc_final) : Json(nullptr);
  out["pbsc_thresholds"] = thresholds_json(settings.pbsc);
  out["realism"] = settings.realism.enabled;
  out["seed"] = settings.realism.seed;
  out["samples"] = s.samples;
  out["dt"] = settings.dt;
  out["control_period"] = settings.control_period > 0 ? settings.control_period : settings.dt;
  // Per input, over the logged samples (the CSV rows): peak |u| commanded and applied, peak motor
  // speed |G·ω|, and the fraction of samples at which the actuator limited the command.
  Json inputs = Json::array();
  for (std::size_t i = 0; i < s.inputs.size(); ++i) {
    const InputSummary& in = s.inputs[i];
    inputs.push_back({{"name", Model::input_names[i]},
                      {"peak_u_cmd", in.peak_u_cmd},
                      {"peak_u", in.peak_u},
                      {"peak_speed", in.peak_speed},
                      {"limited_fraction", in.limited_fraction}});
  }
  out["inputs"] = inputs;
  out["traction"] = traction_json<Model>(s.traction);
  // The traction-limited command (ControlLoop::Config::traction_margin): null when off.
  const TractionLimitSummary& limit = s.traction_limit;
  out["traction_limit"] =
      limit.margin > 0
          ? Json{{"margin", limit.margin},           {"samples", limit.samples},
                 {"scaled_samples", limit.scaled},   {"scaled_fraction", limit.fraction},
                 {"least_scale", limit.least_scale}, {"least_scale_time", time_or_null(limit.least_scale_time)},
                 {"mean_scale", limit.mean_scale},   {"infeasible_samples", limit.infeasible}}
          : Json(nullptr);
  out["zero_order_hold"] = true;
  out["csv_rows"] =
      "one per control sample; commanded inputs held constant over the sample that starts at the row, applied "
      "inputs as at the row's time";
  return out;
}

// The traction block's figures (runtime/pcdgen/traction.hpp), null for a model without one.
template <class Model>
Json traction_json(const TractionSummary& t) {
  if (!t.present) return nullptr;
  Json contacts = Json::array();
  if constexpr (HasTraction<Model>)
    for (std::size_t k = 0; k < t.contact_peak.size(); ++k)
      contacts.push_back({{"name", Model::contact_names[k]},
                          {"mu", Model::contact_mu[k]},
                          {"peak_ratio", t.contact_peak[k]},
                          {"exceeded_samples", t.contact_exceeded[k]}});
  return {{"samples", t.samples},
          {"exceeded_samples", t.exceeded},
          {"exceeded_fraction", t.fraction},
          {"peak_ratio", t.peak_ratio},
          {"peak_time", time_or_null(t.peak_time)},
          {"peak_contact", contacts.empty() || t.peak_contact < 0 ? Json(nullptr) : contacts[t.peak_contact]["name"]},
          {"contacts", contacts}};
}

inline Json distribution_json(const std::vector<double>& values) {
  const Distribution d = distribution(values);
  Json out = {{"median", d.median}, {"p90", d.p90}, {"worst", d.worst}};
  if (d.not_finite > 0) out["not_finite"] = d.not_finite;  // runs left out: value not established
  return out;
}

// The approach to a run's first contact (clearance.hpp's ContactApproach); null if it never touched.
inline Json contact_json(const ContactApproach& c) {
  if (!c.touched) return nullptr;
  return {{"t", c.t}, {"approach_samples", c.approach_samples}, {"clipped_samples", c.clipped_samples}};
}

inline Json monte_carlo_run_json(const MonteCarloRun& r) {
  Json out = {{"seed", r.seed},         {"stopped", r.stopped},       {"success", r.success},
              {"t_stop", r.t_stop},     {"error_s_final", r.error_s}, {"error_r_max", r.error_r},
              {"phi_s_final", r.phi_s}, {"peak_u_cmd", r.peak_u_cmd}, {"limited_fraction", r.limited_fraction}};
  out["q0"] = r.start;
  // null without a traction block; a peak ratio that is not finite (a contact with N ≤ 0) is the
  // string "inf", so that it cannot be read as a missing value.
  out["traction"] =
      r.traction
          ? Json{{"exceeded_fraction", r.traction_fraction},
                 {"peak_ratio", std::isfinite(r.traction_peak_ratio) ? Json(r.traction_peak_ratio) : Json("inf")}}
          : Json(nullptr);
  // null without obstacles; a clearance that is not finite is the string "nan".
  out["clearance"] = r.obstacles
                         ? Json{{"least", std::isfinite(r.clearance_least) ? Json(r.clearance_least) : Json("nan")},
                                {"start_draws", r.start_draws},
                                {"switch_refused_candidates", r.switch_refused_candidates},
                                {"switch_fallbacks", r.switch_fallbacks},
                                {"contact", contact_json(r.contact)}}
                         : Json(nullptr);
  return out;
}

// The study's clearance (docs/obstacles.md): the least over every sample of every run, the runs
// that touched an obstacle or a robot (least ≤ 0, or not finite), the runs with no clear start.
inline Json monte_carlo_clearance_json(const std::vector<MonteCarloRun>& runs) {
  if (runs.empty() || !runs.front().obstacles) return nullptr;
  double least = std::numeric_limits<double>::infinity();
  int not_clear = 0, clipped_approach = 0, no_clear_start = 0, redrawn = 0, refusing = 0;
  long refused = 0, fallbacks = 0;
  std::vector<double> per_run;
  for (const MonteCarloRun& r : runs) {
    if (r.start_draws == 0) {
      ++no_clear_start;
      continue;
    }
    redrawn += r.start_draws > 1 ? 1 : 0;
    least = least_of(least, r.clearance_least);
    not_clear += r.clearance_least > 0 ? 0 : 1;
    clipped_approach += r.contact.touched && r.contact.clipped_samples > 0 ? 1 : 0;
    per_run.push_back(r.clearance_least);
    refused += r.switch_refused_candidates;
    fallbacks += r.switch_fallbacks;
    refusing += r.switch_refused_candidates > 0 ? 1 : 0;
  }
  return {{"least", std::isfinite(least) ? Json(least)
                    : std::isnan(least)  ? Json("nan")
                                         : Json(nullptr)},
          {"runs_not_clear", not_clear},
          // Of those, the runs where an input was clipped on the approach to the first contact.
          {"runs_not_clear_clipped_approach", clipped_approach},
          {"runs_without_a_clear_start", no_clear_start},
          {"starts_redrawn", redrawn},
          // The PBSC's obstacle rule: the manifolds it refused over all runs, and the runs it refused any in.
          {"switch_refused_candidates", refused},
          {"runs_with_refused_switches", refusing},
          {"switch_fallbacks", fallbacks},
          // distribution()'s "worst" is its largest value, the best clearance: only its median here.
          {"median_of_run_least", distribution(per_run).median}};
}

// The study's result from its runs (in seed order).
template <class Model>
Json monte_carlo_json(const std::vector<MonteCarloRun>& runs, const SimulationSettings& settings,
                      const MonteCarloSettings& mc, const std::string& controller) {
  Json list = Json::array();
  std::vector<double> errors_s, errors_r, stops, peaks;
  int stopped = 0, successes = 0;
  for (const MonteCarloRun& r : runs) {
    list.push_back(monte_carlo_run_json(r));
    stopped += r.stopped ? 1 : 0;
    successes += r.success ? 1 : 0;
    errors_s.push_back(r.error_s);
    errors_r.push_back(r.error_r);
    peaks.push_back(r.peak_u_cmd);
    if (r.stopped) stops.push_back(r.t_stop);
  }
  const double count = runs.empty() ? 1.0 : static_cast<double>(runs.size());
  Json out;
  out["system"] = Model::name;
  out["controller"] = controller;
  out["runs"] = list;
  out["count"] = runs.size();
  out["stop_rate"] = stopped / count;
  out["success_rate"] = successes / count;
  out["success_rule"] = {
      {"stopped", true},
      {"phi_s_final_at_most", runs.empty() ? 0.0 : runs.front().stop_phi},
      {"position_tolerance", std::isinf(mc.position_tolerance) ? Json(nullptr) : Json(mc.position_tolerance)},
      {"heading_tolerance_rad", mc.heading_tolerance},
      {"clearance_positive", mc.obstacles != nullptr}};  // on every sample, with obstacles
  out["initial_box"] = {{"s", mc.box_s}, {"r", mc.box_r}};
  out["parameter_spread"] = settings.realism.enabled ? settings.realism.parameter_spread : 0.0;
  out["spread_parameters"] = spread_parameter_names<Model>(out["parameter_spread"].get<double>());
  out["realism"] = settings.realism.enabled;
  // What every run used, as a single run's summary states it.
  out["t_final"] = settings.t_final;
  out["dt"] = settings.dt;
  out["control_period"] = settings.control_period > 0 ? settings.control_period : settings.dt;
  out["pbsc_thresholds"] = thresholds_json(settings.pbsc);
  out["inertia_error"] = settings.robustness.inertia_error;
  out["error_s_final"] = distribution_json(errors_s);
  out["error_r_max"] = distribution_json(errors_r);
  out["t_stop"] = distribution_json(stops);
  out["peak_u_cmd"] = distribution_json(peaks);
  out["clearance"] = monte_carlo_clearance_json(runs);
  return out;
}

}  // namespace pcdgen
