// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The generated simulator's command line (what `pcdgen simulate` passes it, docs/cli.md):
//   --controller pbvc|pbsc|cancellation|adaptive-pbvc|robust-pbsc [--t-final T] [--dt H] [--rate HZ]
//   [switching, realism and robustness options (--inertia-error, --adaptation-gain, --sliding-gain, --sliding-layer)]
//   [--divergence-bound X] [--constraint-tol X] [--gain NAME=VALUE]... [--stop-phi X]
//   [--monte-carlo N [--mc-first-seed K] ...] [--csv FILE] [--json FILE]
// --gain and --stop-phi replace the spec's gains and stop level (what `pcdgen tune` searches over).
// Defaults are the generated model's (its simulation block, Gains::pbsc_thresholds, realism).
// Parsing reports an error instead of exiting, so it can be tested.
#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "pcdgen/monte_carlo.hpp"
#include "pcdgen/settings.hpp"
#include "pcdgen/simulation.hpp"

namespace pcdgen {

struct SimulatorCommand {
  SimulationSettings settings;
  MonteCarloSettings monte_carlo;  // runs = 0: one run with CSV and summary
  std::string controller = "pbvc";
  std::string csv_path, json_path;  // empty: no CSV; the summary on standard output
  bool quiet = false;
  // --gain NAME=VALUE in order: a scalar gain by its spec name, or bs, kp, kd (every diagonal
  // entry) or bs.I, kp.I, kd.I (entry I, from 0). Applied after the per-controller gains.
  std::vector<std::pair<std::string, double>> gains;
  double stop_phi = 0;  // > 0: the stopping rule's level on ϕs of the controller run
  int first_seed = 1;   // Monte Carlo: runs first_seed, first_seed + 1, ...
};

template <class Model>
SimulatorCommand default_simulator_command() {
  SimulatorCommand c;
  SimulationSettings& s = c.settings;
  s.t_final = Model::default_t_final;
  s.dt = Model::default_dt;
  s.control_period = Model::default_control_rate > 0 ? 1.0 / Model::default_control_rate : 0.0;
  s.pbsc = typename Model::Gains{}.pbsc_thresholds;
  s.realism = Model::realism;
  return c;
}

// A number as strtod reads it (so "inf" is a valid divergence bound), or false.
inline bool parse_number(const char* text, double& out) noexcept {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0';
}

// Parses argv into `c` (which holds the defaults); returns an error message, empty when fine.
inline std::string parse_simulator_command(int argc, const char* const* argv, SimulatorCommand& c) {
  SimulationSettings& s = c.settings;
  RealismSettings& real = s.realism;
  MonteCarloSettings& mc = c.monte_carlo;
  using Setter = std::function<void(double)>;
  struct NumberOption {
    std::string flag;
    Setter set;
    double whole_up_to = 0;  // > 0: a whole number in [0, whole_up_to] (cast to an integer type)
  };
  std::vector<NumberOption> numbers = {
      {"t-final", [&](double v) { s.t_final = v; }},
      {"dt", [&](double v) { s.dt = v; }},
      {"rate", [&](double v) { s.control_period = 1.0 / v; }},
      {"separation", [&](double v) { s.pbsc.separation = v; }},  // D − 2δm of (28), as the runtime uses it
      {"seed", [&](double v) { real.seed = static_cast<unsigned>(v); }, 4294967295.0},
      {"monte-carlo", [&](double v) { mc.runs = static_cast<int>(v); }, 1e6},
      {"mc-first-seed", [&](double v) { c.first_seed = static_cast<int>(v); }, 1e9},
      {"stop-phi", [&](double v) { c.stop_phi = v; }},
      {"mc-box-s", [&](double v) { mc.box_s = v; }},
      {"mc-box-r", [&](double v) { mc.box_r = v; }},
      {"mc-position-tol", [&](double v) { mc.position_tolerance = v; }},
      {"mc-heading-tol", [&](double v) { mc.heading_tolerance = v; }},
      {"divergence-bound", [&](double v) { s.divergence_bound = v; }},
      {"constraint-tol", [&](double v) { s.constraint_tolerance = v; }},
      {"inertia-error", [&](double v) { s.robustness.inertia_error = v; }},
      {"adaptation-gain", [&](double v) { s.robustness.adaptation_gain = v; }},
      {"sliding-gain", [&](double v) { s.robustness.sliding_gain = v; }},
      {"sliding-layer", [&](double v) { s.robustness.sliding_layer = v; }},
  };
  for (const auto& f : switching_fields)
    if (!f.flag.empty()) numbers.push_back({std::string(f.flag), [&s, m = f.member](double v) { s.pbsc.*m = v; }});
  // Any realism value turns realism on.
  for (const auto& f : realism_fields)
    numbers.push_back({std::string(f.flag), [&real, m = f.member](double v) {
                         set_realism_field(real, m, v);
                         real.enabled = true;
                       }});

  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    const char* next = i + 1 < argc ? argv[i + 1] : nullptr;
    if (a == "--no-settle")
      s.pbsc.settle = false;
    else if (a == "--realism")
      real.enabled = true;
    else if (a == "--no-realism")
      real.enabled = false;
    else if (a == "--quiet")
      c.quiet = true;
    else if (a == "--gain") {
      if (!next) return "--gain needs NAME=VALUE";
      const std::string_view text = next;
      const std::size_t equals = text.find('=');
      double v = 0;
      if (equals == std::string_view::npos || equals == 0 || !parse_number(next + equals + 1, v) || !std::isfinite(v))
        return "--gain needs NAME=VALUE with a finite number, got '" + std::string(text) + "'";
      c.gains.emplace_back(std::string(text.substr(0, equals)), v);
      ++i;
    } else if (a == "--controller" || a == "--csv" || a == "--json") {
      if (!next) return std::string(a) + " needs a value";
      (a == "--controller" ? c.controller : a == "--csv" ? c.csv_path : c.json_path) = next;
      ++i;
    } else {
      const NumberOption* option = nullptr;
      for (const auto& o : numbers)
        if (a.substr(0, 2) == "--" && a.substr(2) == o.flag) option = &o;
      if (!option) return "unknown option '" + std::string(a) + "'";
      if (!next) return std::string(a) + " needs a value";
      double v = 0;
      if (!parse_number(next, v)) return std::string(a) + " needs a number, got '" + next + "'";
      if (option->whole_up_to > 0 && !(v >= 0 && v <= option->whole_up_to && v == std::floor(v)))
        return std::string(a) + " needs a whole number from 0 to " +
               std::to_string(static_cast<long>(option->whole_up_to)) + ", got '" + next + "'";
      if (const auto rule = number_option_rule(option->flag); rule && !satisfies(*rule, v))
        return std::string(a) + " needs " + rule_text(*rule) + ", got '" + next + "'";
      option->set(v);
      ++i;
    }
  }
  if (c.controller == "pbvc")
    s.controller = Controller::pbvc;
  else if (c.controller == "pbsc")
    s.controller = Controller::pbsc;
  else if (c.controller == "cancellation")
    s.controller = Controller::cancellation;
  else if (c.controller == "adaptive-pbvc")
    s.controller = Controller::adaptive_pbvc;
  else if (c.controller == "robust-pbsc")
    s.controller = Controller::robust_pbsc;
  else
    return "--controller is pbvc, pbsc, cancellation, adaptive-pbvc or robust-pbsc, not '" + c.controller + "'";
  // Each option's own range is checked above; this is their combination with the spec's defaults.
  if (const std::string problem = run_length_problem(s.t_final, s.dt, s.control_period); !problem.empty())
    return problem;
  if (mc.runs > 0 && c.first_seed < 1) return "--mc-first-seed needs a whole number from 1";
  if (static_cast<double>(c.first_seed) + mc.runs - 1 > 4294967295.0) return "--mc-first-seed + runs exceeds the seeds";
  return {};
}

// The diagonal gain `name` (bs, kp, kd) of G, or nullptr.
template <class Model>
double* diagonal_gain_entries(typename Model::Gains& G, std::string_view name, std::size_t& size) {
  if (name == "bs") return size = G.bs.size(), G.bs.data();
  if (name == "kp") return size = G.kp.size(), G.kp.data();
  if (name == "kd") return size = G.kd.size(), G.kd.data();
  return nullptr;
}

// Sets the --gain values and --stop-phi in G; an error message for an unknown gain or entry, or a
// negative damping or stiffness, empty when fine.
template <class Model>
std::string apply_gains(const SimulatorCommand& c, typename Model::Gains& G) {
  for (const auto& [name, value] : c.gains) {
    const std::size_t dot = name.find('.');
    const std::string base = name.substr(0, dot);
    std::size_t size = 0;
    if (double* entries = diagonal_gain_entries<Model>(G, base, size)) {
      if (!(value >= 0)) return "--gain " + name + " needs a number ≥ 0";
      if (dot == std::string::npos) {
        for (std::size_t i = 0; i < size; ++i) entries[i] = value;
        continue;
      }
      const std::string index = name.substr(dot + 1);
      double i = -1;
      if (index.empty() || !parse_number(index.c_str(), i) || i != std::floor(i) || i < 0 ||
          i >= static_cast<double>(size))
        return "--gain " + name + ": " + base + " has entries 0 to " + std::to_string(size - 1);
      entries[static_cast<std::size_t>(i)] = value;
      continue;
    }
    const int k = Model::gain_index(name);
    if (k < 0) return "--gain: '" + name + "' is not a gain of " + Model::name + " (nor bs, kp, kd)";
    Model::gain(G, k) = value;
  }
  if (c.stop_phi > 0) (pbvc_supervised(c.settings.controller) ? G.pbvc_stop : G.pbsc_stop).phi = c.stop_phi;
  return {};
}

// What a generated system must provide for the options in `c`: the robustness study's inertia error
// and the Sec. IV-D controllers need parameters marked uncertain, and those controllers also the
// structure the generator proved (Model::uncertainty_note says why it is missing). Empty when fine.
template <class Model>
std::string check_simulator_command(const SimulatorCommand& c) {
  const SimulationSettings& s = c.settings;
  if (s.robustness.inertia_error > 0 && Model::uncertain_count == 0)
    return std::string("--inertia-error needs parameters marked 'uncertain' in the spec; ") + Model::name +
           " marks none";
  if (uses_uncertainty(s.controller) && !Model::uncertainty_available)
    return "--controller " + c.controller + " needs the structure of Sec. IV-D, which " + Model::name +
           " lacks: " + Model::uncertainty_note;
  return {};
}

// parse_simulator_command, then check_simulator_command.
template <class Model>
std::string parse_simulator_command_for(int argc, const char* const* argv, SimulatorCommand& c) {
  std::string error = parse_simulator_command(argc, argv, c);
  return error.empty() ? check_simulator_command<Model>(c) : error;
}

}  // namespace pcdgen
