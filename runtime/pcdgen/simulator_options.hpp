// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The generated simulator's command line (what `pcdgen simulate` passes it, docs/cli.md):
//   --controller pbvc|pbsc|cancellation|adaptive-pbvc|robust-pbsc [--t-final T] [--dt H] [--rate HZ]
//   [switching, realism and robustness options (--inertia-error, --adaptation-gain, --sliding-gain, --sliding-layer)]
//   [--divergence-bound X] [--constraint-tol X] [--gain NAME=VALUE]... [--stop-phi X] [--traction-limit[=MARGIN]]
//   [--monte-carlo N [--mc-first-seed K] ...] [--csv FILE] [--json FILE]
// --gain and --stop-phi replace the spec's gains and stop level (what `pcdgen tune` searches over).
// Defaults are the generated model's (its simulation block, Gains::pbsc_thresholds, realism).
// Parsing reports an error instead of exiting, so it can be tested.
#include <cmath>
#include <cstdlib>
#include <functional>
#include <initializer_list>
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
  // The plant: "ideal" (simulation.hpp, the constraint exact) or "mujoco" (the spec's plant block,
  // mujoco_simulation.hpp), whose geoms then get the sliding friction `friction` if it is > 0.
  std::string plant = "ideal";
  double friction = 0;
  int first_seed = 1;  // Monte Carlo: runs first_seed, first_seed + 1, ...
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
  s.traction_margin = model_traction_margin<Model>();  // --traction-limit=M / --no-traction-limit override it
  return c;
}

// A number as strtod reads it (so "inf" is a valid divergence bound), or false.
inline bool parse_number(const char* text, double& out) noexcept {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0';
}

// One option of the simulator, under both of its spellings: `--t-final 5` on the command line and
// `t_final=5` in Python's simulate() (python_binding.hpp). Both walk this one table, so an option,
// its range and its messages exist once.
struct SimulatorOption {
  enum class Takes {
    number,  // a number within number_option_rule(flag), if it has one
    whole,   // a whole number in [0, whole_up_to]
    text,    // a word (--controller pbsc)
    toggle,  // --X / --no-X; a bool in Python
    gain,    // NAME=VALUE; a dict {NAME: VALUE} in Python
    // --X alone (the value `preset`) or --X=V, V within number_option_rule(flag); in Python True
    // (preset), False (off: 0) or a number.
    optional_number,
  };
  std::string flag;  // the command line's name without "--"; the keyword is it with '_' for '-'
  Takes takes = Takes::number;
  std::function<void(double)> number = {};
  std::function<void(const std::string&)> text = {};
  std::function<void(bool)> toggle = {};
  double whole_up_to = 0;
  // Why Python's simulate() does not take it (its outputs and the Monte Carlo study are the
  // command line's); nullptr: it does.
  const char* not_a_keyword = nullptr;
  double preset = 0;  // optional_number: the value of --X alone
};

// How an option is named in a message: "--t-final" for the command line, "t_final" for Python.
inline std::string option_spelling(const std::string& flag, bool keyword) {
  if (!keyword) return "--" + flag;
  std::string out = flag;
  for (char& ch : out)
    if (ch == '-') ch = '_';
  return out;
}

// The options of `c`, each writing into it.
inline std::vector<SimulatorOption> simulator_options(SimulatorCommand& c) {
  using Takes = SimulatorOption::Takes;
  SimulationSettings& s = c.settings;
  RealismSettings& real = s.realism;
  MonteCarloSettings& mc = c.monte_carlo;
  const char* outputs = "the command line's outputs and Monte Carlo study";
  const auto number = [](const char* flag, std::function<void(double)> set) {
    return SimulatorOption{flag, Takes::number, std::move(set)};
  };
  std::vector<SimulatorOption> o = {
      number("t-final", [&](double v) { s.t_final = v; }),
      number("dt", [&](double v) { s.dt = v; }),
      number("rate", [&](double v) { s.control_period = 1.0 / v; }),
      number("separation", [&](double v) { s.pbsc.separation = v; }),  // D − 2δm of (28), as the runtime uses it
      number("stop-phi", [&](double v) { c.stop_phi = v; }),
      number("divergence-bound", [&](double v) { s.divergence_bound = v; }),
      number("constraint-tol", [&](double v) { s.constraint_tolerance = v; }),
      number("inertia-error", [&](double v) { s.robustness.inertia_error = v; }),
      number("adaptation-gain", [&](double v) { s.robustness.adaptation_gain = v; }),
      number("sliding-gain", [&](double v) { s.robustness.sliding_gain = v; }),
      number("sliding-layer", [&](double v) { s.robustness.sliding_layer = v; }),
      {"seed", Takes::whole, [&](double v) { real.seed = static_cast<unsigned>(v); }, {}, {}, 4294967295.0},
      {"controller", Takes::text, {}, [&](const std::string& v) { c.controller = v; }},
      {"plant", Takes::text, {}, [&](const std::string& v) { c.plant = v; }},
      number("friction", [&](double v) { c.friction = v; }),
      // Alone: 0.95 of the cone, below the 0.99 at which the MuJoCo summary counts a contact at the
      // cone, and a margin for the model's error in N and μ.
      {"traction-limit", Takes::optional_number, [&](double v) { s.traction_margin = v; }, {}, {}, 0, nullptr, 0.95},
      {"gain", Takes::gain},
      {"realism", Takes::toggle, {}, {}, [&](bool on) { real.enabled = on; }},
      {"settle", Takes::toggle, {}, {}, [&](bool on) { s.pbsc.settle = on; }},
      {"quiet", Takes::toggle, {}, {}, [&](bool on) { c.quiet = on; }, 0, outputs},
      {"csv", Takes::text, {}, [&](const std::string& v) { c.csv_path = v; }, {}, 0, outputs},
      {"json", Takes::text, {}, [&](const std::string& v) { c.json_path = v; }, {}, 0, outputs},
      {"monte-carlo", Takes::whole, [&](double v) { mc.runs = static_cast<int>(v); }, {}, {}, 1e6, outputs},
      {"mc-first-seed", Takes::whole, [&](double v) { c.first_seed = static_cast<int>(v); }, {}, {}, 1e9, outputs},
  };
  for (const auto& [flag, member] : std::initializer_list<std::pair<const char*, double MonteCarloSettings::*>>{
           {"mc-box-s", &MonteCarloSettings::box_s},
           {"mc-box-r", &MonteCarloSettings::box_r},
           {"mc-position-tol", &MonteCarloSettings::position_tolerance},
           {"mc-heading-tol", &MonteCarloSettings::heading_tolerance}})
    o.push_back({flag, Takes::number, [&mc, m = member](double v) { mc.*m = v; }, {}, {}, 0, outputs});
  for (const auto& f : switching_fields)
    if (!f.flag.empty())
      o.push_back({std::string(f.flag), Takes::number, [&s, m = f.member](double v) { s.pbsc.*m = v; }});
  // Any realism value turns realism on.
  for (const auto& f : realism_fields)
    o.push_back({std::string(f.flag), Takes::number, [&real, m = f.member](double v) {
                   set_realism_field(real, m, v);
                   real.enabled = true;
                 }});
  return o;
}

// Gives a number or whole-number option the value v (`text` as the user wrote it); the error
// names the option as `spelled`. Empty when fine.
inline std::string set_number_option(const SimulatorOption& o, double v, const std::string& text,
                                     const std::string& spelled) {
  if (o.takes == SimulatorOption::Takes::whole && !(v >= 0 && v <= o.whole_up_to && v == std::floor(v)))
    return spelled + " needs a whole number from 0 to " + std::to_string(static_cast<long>(o.whole_up_to)) + ", got '" +
           text + "'";
  if (const auto rule = number_option_rule(o.flag); rule && !satisfies(*rule, v))
    return spelled + " needs " + rule_text(*rule) + ", got '" + text + "'";
  o.number(v);
  return {};
}

// One --gain NAME=VALUE (or Python's gain={NAME: VALUE} entry), its value finite.
inline std::string add_gain(SimulatorCommand& c, const std::string& name, double value, const std::string& spelled) {
  if (name.empty() || !std::isfinite(value))
    return spelled + " needs NAME=VALUE with a finite number, got '" + name + "=" + std::to_string(value) + "'";
  c.gains.emplace_back(name, value);
  return {};
}

// What the MuJoCo plant does not run: realism and the Monte Carlo study are the built-in plant's
// (its noise and parameter spread stand for what MuJoCo models itself), and the friction is a
// property of MuJoCo's geoms only. Empty when fine.
inline std::string plant_problem(const SimulatorCommand& c, bool keywords) {
  const auto spelled = [keywords](const char* flag, const char* value) {
    return keywords ? option_spelling(flag, true) + "='" + value + "'" : "--" + std::string(flag) + " " + value;
  };
  if (c.plant != "mujoco")
    return c.friction > 0 ? option_spelling("friction", keywords) + " needs " + spelled("plant", "mujoco") : "";
  if (c.monte_carlo.runs > 0) return option_spelling("monte-carlo", keywords) + " runs on the built-in plant only";
  if (c.settings.realism.enabled)
    return std::string(
               "realism (sensor noise, parameter spread) is the built-in plant's; the MuJoCo plant is its own "
               "physics") +
           (keywords ? " (realism=False turns the spec's off)" : "");
  return {};
}

// The options' combination, once all are read: the controller's name, the run's length with the
// spec's defaults, the Monte Carlo seeds. Messages name options as the caller spells them.
inline std::string finish_simulator_command(SimulatorCommand& c, bool keywords) {
  SimulationSettings& s = c.settings;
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
    return option_spelling("controller", keywords) +
           " is pbvc, pbsc, cancellation, adaptive-pbvc or robust-pbsc, not '" + c.controller + "'";
  if (c.plant != "ideal" && c.plant != "mujoco")
    return option_spelling("plant", keywords) + " is ideal or mujoco, not '" + c.plant + "'";
  if (std::string problem = plant_problem(c, keywords); !problem.empty()) return problem;
  // Each option's own range is checked as it is read; this is their combination with the spec's defaults.
  if (const std::string problem = run_length_problem(s.t_final, s.dt, s.control_period); !problem.empty())
    return problem;
  const std::string first_seed = option_spelling("mc-first-seed", keywords);
  if (c.monte_carlo.runs > 0 && c.first_seed < 1) return first_seed + " needs a whole number from 1";
  if (static_cast<double>(c.first_seed) + c.monte_carlo.runs - 1 > 4294967295.0)
    return first_seed + " + runs exceeds the seeds";
  return {};
}

// Parses argv into `c` (which holds the defaults); returns an error message, empty when fine.
inline std::string parse_simulator_command(int argc, const char* const* argv, SimulatorCommand& c) {
  using Takes = SimulatorOption::Takes;
  const std::vector<SimulatorOption> options = simulator_options(c);
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    const char* next = i + 1 < argc ? argv[i + 1] : nullptr;
    const SimulatorOption* option = nullptr;
    bool negated = false;
    // --X=V is an optional number's value.
    const std::size_t equals = a.find('=');
    const std::string_view name = a.substr(0, equals);
    if (a.substr(0, 2) == "--")
      for (const auto& o : options) {
        if (name.substr(2) == o.flag && (equals == std::string_view::npos || o.takes == Takes::optional_number))
          option = &o;
        if ((o.takes == Takes::toggle || o.takes == Takes::optional_number) && a.substr(2, 3) == "no-" &&
            a.substr(5) == o.flag)
          option = &o, negated = true;
      }
    if (!option) return "unknown option '" + std::string(a) + "'";
    if (option->takes == Takes::optional_number) {
      if (negated) {  // --no-X: off
        option->number(0);
        continue;
      }
      if (equals == std::string_view::npos) {
        option->number(option->preset);
        continue;
      }
      const std::string text(a.substr(equals + 1));
      double v = 0;
      if (!parse_number(text.c_str(), v)) return std::string(name) + " needs a number after '=', got '" + text + "'";
      if (std::string error = set_number_option(*option, v, text, std::string(name)); !error.empty()) return error;
      continue;
    }
    if (option->takes == Takes::toggle) {
      option->toggle(!negated);
      continue;
    }
    if (!next) return std::string(a) + (option->takes == Takes::gain ? " needs NAME=VALUE" : " needs a value");
    ++i;
    if (option->takes == Takes::text) {
      option->text(next);
      continue;
    }
    if (option->takes == Takes::gain) {
      const std::string_view text = next;
      const std::size_t equals = text.find('=');
      double v = 0;
      if (equals == std::string_view::npos || equals == 0 || !parse_number(next + equals + 1, v) || !std::isfinite(v))
        return "--gain needs NAME=VALUE with a finite number, got '" + std::string(text) + "'";
      if (std::string error = add_gain(c, std::string(text.substr(0, equals)), v, "--gain"); !error.empty())
        return error;
      continue;
    }
    double v = 0;
    if (!parse_number(next, v)) return std::string(a) + " needs a number, got '" + next + "'";
    if (std::string error = set_number_option(*option, v, next, std::string(a)); !error.empty()) return error;
  }
  return finish_simulator_command(c, false);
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
std::string apply_gains(const SimulatorCommand& c, typename Model::Gains& G, bool keywords = false) {
  const std::string option = option_spelling("gain", keywords);
  for (const auto& [name, value] : c.gains) {
    const std::size_t dot = name.find('.');
    const std::string base = name.substr(0, dot);
    std::size_t size = 0;
    if (double* entries = diagonal_gain_entries<Model>(G, base, size)) {
      if (!(value >= 0)) return option + " " + name + " needs a number ≥ 0";
      if (dot == std::string::npos) {
        for (std::size_t i = 0; i < size; ++i) entries[i] = value;
        continue;
      }
      const std::string index = name.substr(dot + 1);
      double i = -1;
      if (index.empty() || !parse_number(index.c_str(), i) || i != std::floor(i) || i < 0 ||
          i >= static_cast<double>(size))
        return option + " " + name + ": " + base + " has entries 0 to " + std::to_string(size - 1);
      entries[static_cast<std::size_t>(i)] = value;
      continue;
    }
    const int k = Model::gain_index(name);
    if (k < 0) return option + ": '" + name + "' is not a gain of " + Model::name + " (nor bs, kp, kd)";
    Model::gain(G, k) = value;
  }
  if (c.stop_phi > 0) (pbvc_supervised(c.settings.controller) ? G.pbvc_stop : G.pbsc_stop).phi = c.stop_phi;
  return {};
}

// What a generated system must provide for the options in `c`: the robustness study's inertia error
// and the Sec. IV-D controllers need parameters marked uncertain, and those controllers also the
// structure the generator proved (Model::uncertainty_note says why it is missing). Empty when fine.
template <class Model>
std::string check_simulator_command(const SimulatorCommand& c, bool keywords = false) {
  const SimulationSettings& s = c.settings;
  if (s.robustness.inertia_error > 0 && Model::uncertain_count == 0)
    return option_spelling("inertia-error", keywords) + " needs parameters marked 'uncertain' in the spec; " +
           Model::name + " marks none";
  if (s.traction_margin > 0 && !HasTraction<Model>)
    return option_spelling("traction-limit", keywords) + " needs the spec's traction block; " + Model::name +
           " has none";
  if (uses_uncertainty(s.controller) && !Model::uncertainty_available)
    return option_spelling("controller", keywords) + " " + c.controller + " needs the structure of Sec. IV-D, which " +
           Model::name + " lacks: " + Model::uncertainty_note;
  return {};
}

// parse_simulator_command, then check_simulator_command.
template <class Model>
std::string parse_simulator_command_for(int argc, const char* const* argv, SimulatorCommand& c) {
  std::string error = parse_simulator_command(argc, argv, c);
  return error.empty() ? check_simulator_command<Model>(c) : error;
}

}  // namespace pcdgen
