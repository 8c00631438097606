// What the spec sets up around the model: simulation, gain design, actuators and r bounds.
#include "model/builder.hpp"

#include <fmt/format.h>

#include "pcdgen/settings.hpp"

namespace pcdgen {
namespace model_building {

void Builder::read_simulation() {
  const Simulation& sim = spec_.simulation;
  const unsigned n = model_.n();
  SimulationSetup& out = model_.simulation;
  out.where = sim.where;
  out.q0 = coordinate_values(sim.q0, "simulation.q0", std::vector<ex>(n, 0), nullptr, false);
  // dq0 is keyed by coordinate name too (the velocity of that coordinate).
  out.dq0 = coordinate_values(sim.dq0, "simulation.dq0", std::vector<ex>(n, 0), nullptr, false);
  auto positive = [&](const std::optional<double>& v, double fallback, const char* key) {
    if (!v) return fallback;
    if (!(*v > 0)) error(sim.where, fmt::format("simulation.{} must be positive", key));
    return *v;
  };
  out.t_final = positive(sim.t_final, 20.0, "t_final");
  out.dt = positive(sim.dt, 1e-3, "dt");
  out.control_rate = sim.control_rate ? positive(sim.control_rate, 0.0, "control_rate") : 0.0;
  out.realism = sim.realism.value;
  if (out.control_rate > 0 && out.dt > 1.0 / out.control_rate + 1e-15)
    error(sim.where, "simulation.dt must not exceed the control period 1/control_rate");
  if (const std::string problem =
          run_length_problem(out.t_final, out.dt, out.control_rate > 0 ? 1 / out.control_rate : 0);
      !problem.empty())
    error(sim.where, "simulation: " + problem);
}

// design.vary names scalar gains that the PBVC profile uses; their spec value is the
// hand-chosen design the result is compared with (the PBVC override if there is one).
void Builder::read_design() {
  const DesignSpec& d = spec_.design;
  DesignSetup& out = model_.design;
  out.where = d.where;
  out.points = d.points.value_or(0);
  out.window = d.window.value_or(0.0);
  const ControlGoal& goal = model_.control;
  for (const auto& range : d.vary) {
    const ParameterSymbol* gain = nullptr;
    for (const auto& g : goal.gains)
      if (g.name.name == range.name.text) gain = &g;
    bool in_profile = false;
    for (const auto& e : goal.pbvc_profile) in_profile |= gain && e.has(gain->name.symbol);
    if (!in_profile) {
      std::string used;
      for (const auto& g : goal.gains) {
        bool uses = false;
        for (const auto& e : goal.pbvc_profile) uses |= e.has(g.name.symbol);
        if (uses) used += (used.empty() ? "" : ", ") + g.name.name;
      }
      error(range.name.where,
            fmt::format("design.vary: '{}' is not a gain of the PBVC profile ({})", range.name.text,
                        used.empty() ? "the profile uses no gains" : "gains in the profile: " + used));
      continue;
    }
    double value = gain->value;
    for (const auto& [name, v] : goal.pbvc.gains)
      if (name == range.name.text) value = v;
    out.vary.push_back({range.name.text, gain->name.symbol, range.lower, range.upper, value, range.name.where});
  }
}

// actuation.actuators: a declared input name applies to that input of every agent, an indexed
// one (u_right2) to one agent and replaces the declared entry there.
void Builder::read_actuators() {
  const std::vector<ActuatorSpec>& given = spec_.actuation.actuators;
  model_.actuators.assign(model_.inputs.size(), ActuatorSetup{});
  auto setup = [](const ActuatorSpec& a) { return ActuatorSetup{a.actuator.value, true, a.input.where}; };
  const std::size_t per_agent = t_.inputs.size();
  std::vector<bool> known(given.size(), false);
  // Declared names first (every agent), then model names (one input), so the latter win.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t g = 0; g < given.size(); ++g) {
      const std::string& key = given[g].input.text;
      for (std::size_t i = 0; i < model_.inputs.size(); ++i) {
        const bool match =
            pass == 0 ? model_.agent_count > 0 && t_.inputs[i % per_agent].name == key : model_.inputs[i].name == key;
        if (match) model_.actuators[i] = setup(given[g]), known[g] = true;
      }
    }
  for (std::size_t g = 0; g < given.size(); ++g) {
    if (known[g]) continue;
    std::string list;
    for (const auto& u : t_.inputs) list += (list.empty() ? "" : ", ") + u.name;
    error(given[g].input.where, fmt::format("actuation.actuators: '{}' is not an input (inputs: {})",
                                            given[g].input.text, list.empty() ? "none" : list));
  }
}

void Builder::read_bounds() {
  const unsigned nr = model_.nr();
  model_.r_bounds.assign(nr, {-3.141592653589793, 3.141592653589793});
  model_.r_bounded.assign(nr, false);
  SymbolTable numbers;
  numbers.symbols = constants_table().symbols;
  for (const auto& [key, bound] : spec_.bounds) {
    const auto idx = coordinates_named(key, true);
    if (idx.empty()) {
      error(bound.lower.where, fmt::format("bounds: '{}' is not a shape coordinate (bounds are given for r)", key));
      continue;
    }
    const auto lo = constant(bound.lower, numbers), hi = constant(bound.upper, numbers);
    if (!lo || !hi) continue;
    if (!(*lo < *hi)) {
      error(bound.lower.where, fmt::format("bounds.{}: lower bound {} is not below upper bound {}", key, *lo, *hi));
      continue;
    }
    for (unsigned i : idx) {
      model_.r_bounds[i - model_.ns()] = {*lo, *hi};
      model_.r_bounded[i - model_.ns()] = true;
    }
  }
}

}  // namespace model_building

}  // namespace pcdgen
