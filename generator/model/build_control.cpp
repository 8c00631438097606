// The control goal: gains, targets, the potential phi_s (given, formation eq. 36, or quadratic),
// and the PBVC and PBSC settings.
#include "model/builder.hpp"

#include <fmt/format.h>

namespace pcdgen {
namespace model_building {

void Builder::read_gains() {
  for (const auto& g : spec_.control.gains) {
    ParameterSymbol gain;
    gain.name = NamedSymbol{g.name.text, GiNaC::symbol(g.name.text), g.name.where};
    gain.value = g.value;
    model_.control.gains.push_back(std::move(gain));
  }
}

void Builder::read_control() {
  const Control& c = spec_.control;
  ControlGoal& goal = model_.control;
  goal.present = c.present;
  goal.where = c.where;
  if (!c.present) return;
  goal.gain_lists = c.gain_lists;
  goal.pbsc_thresholds = c.pbsc.thresholds;
  const unsigned n = model_.n(), ns = model_.ns();
  goal.target_given.assign(n, false);
  goal.target = coordinate_values(c.target, "control.target", std::vector<ex>(n, 0), &goal.target_given, false);
  const unsigned nr = model_.nr();
  auto overrides = [&](const std::vector<Parameter>& given, const std::map<std::string, GainList>& lists,
                       ControllerGoal& out, const char* what) {
    for (const auto& g : given) {
      bool known = false;
      for (const auto& existing : goal.gains) known |= existing.name.name == g.name.text;
      if (g.name.text == "bs" || g.name.text == "kp" || g.name.text == "kd") {
        if (!(g.value > 0))
          error(g.name.where, fmt::format("{}.{} must be positive (got {})", what, g.name.text, g.value));
        out.diagonal[g.name.text] = DiagonalOverride{{g.value}, true, g.name.where};
        if (known) out.gains.emplace_back(g.name.text, g.value);  // the scalar symbol, for this controller
        continue;
      }
      if (!known)
        error(g.name.where,
              fmt::format("{}: '{}' must be a scalar gain of control.gains, or bs, kp or kd", what, g.name.text));
      out.gains.emplace_back(g.name.text, g.value);
    }
    for (const auto& [name, list] : lists) {
      for (std::size_t i = 0; i < list.values.size(); ++i)
        if (!(list.values[i] > 0))
          error(list.entries[i], fmt::format("{}.{} must be positive (got {})", what, name, list.values[i]));
      // bs has one entry per column of Ds, known after the decomposition (analysis/control_terms.cpp).
      if (name != "bs" && list.values.size() != nr)
        error(list.where, fmt::format("{}.{} has {} values; it needs {}, one per shape coordinate (or one scalar)",
                                      what, name, list.values.size(), nr));
      out.diagonal[name] = DiagonalOverride{list.values, false, list.where};
    }
  };
  overrides(c.pbvc.gains, c.pbvc.gain_lists, goal.pbvc, "control.pbvc.gains");
  overrides(c.pbsc.gains, c.pbsc.gain_lists, goal.pbsc, "control.pbsc.gains");
  goal.pbvc.given = goal.pbsc.given = goal.target_given;
  goal.pbvc.target = coordinate_values(c.pbvc.target, "control.pbvc.target", goal.target, &goal.pbvc.given, false);
  goal.pbsc.target = coordinate_values(c.pbsc.target, "control.pbsc.target", goal.target, &goal.pbsc.given, false);

  const SymbolTable table = global_table(true, false);
  if (c.potential) {
    try {
      goal.phi_s = parse_expression(*c.potential, table);
      check_defined(goal.phi_s, c.potential->where, true);
      goal.phi_s_origin = "expression";
      for (const auto* group : {&model_.r, &model_.ds, &model_.dr})
        for (const auto& sym : *group)
          if (goal.phi_s.has(sym.symbol))
            error(c.potential->where,
                  fmt::format("control.potential depends on {}; ϕs is a function of s only", sym.name));
    } catch (const SpecError& e) {
      errors_.push_back(e);
    }
  } else if (c.formation) {
    formation_potential(*c.formation);
  } else if (!c.target.empty()) {
    // The quadratic potential of Theorem 4's proof, with gain ks when the spec has one.
    ex gain = 1;
    for (const auto& g : goal.gains)
      if (g.name.name == "ks") gain = g.name.symbol;
    for (unsigned i = 0; i < ns; ++i) goal.phi_s += gain / 2 * GiNaC::pow(model_.s[i].symbol - goal.target[i], 2);
    goal.phi_s_origin = "quadratic default: ks/2 |s - s_d|^2";
  }

  if (c.obstacles) obstacle_potential(*c.obstacles);  // build_obstacles.cpp
  free_shape_coordinates();
  std::vector<ex> r_target(goal.target.begin() + ns, goal.target.end());
  if (c.pbvc.present) {
    std::map<std::string, AgentValues> profile;
    for (const auto& [key, text] : c.pbvc.profile) profile[key] = AgentValues{{text}, text.where};
    goal.pbvc_profile = r_target;
    const SymbolTable timed = global_table(false, true);
    for (const auto& [key, text] : c.pbvc.profile) {
      const auto idx = coordinates_named(key, true);
      if (idx.empty()) {
        error(text.where, fmt::format("control.pbvc.profile: '{}' is not a shape coordinate", key));
        continue;
      }
      try {
        const ex e = parse_expression(text, timed);
        check_defined(e, text.where, true);
        for (unsigned i : idx) goal.pbvc_profile[i - ns] = e;
      } catch (const SpecError& e) {
        errors_.push_back(e);
      }
    }
    goal.pbvc.stop = c.pbvc.stop;
  }
  if (c.pbsc.present) {
    for (const auto& element : c.pbsc.switching) {
      std::map<std::string, AgentValues> values;
      for (const auto& [key, text] : element) values[key] = AgentValues{{text}, text.where};
      goal.pbsc_switching.push_back(coordinate_values(values, "control.pbsc.switching", r_target, nullptr, true));
    }
    goal.pbsc.stop = c.pbsc.stop;
  }
}

// control.free: shape coordinates the goal leaves free. Sound only for a coordinate the s-dynamics
// do not see: with M and As free of it, Ds, Hs and Theorem 3's manifolds G_σ do not depend on
// it, so an unregulated value changes nothing the theorems use. It may not be given a target, a
// profile or a switching value, which would mean the opposite.
void Builder::free_shape_coordinates() {
  const Control& c = spec_.control;
  ControlGoal& goal = model_.control;
  const unsigned ns = model_.ns();
  goal.r_free.assign(model_.nr(), false);
  auto names_it = [&](const std::map<std::string, AgentValues>& values, const std::string& key) {
    return values.count(key) > 0;
  };
  for (const Name& f : c.free) {
    const auto idx = coordinates_named(f.text, true);
    if (idx.empty()) {
      error(f.where, fmt::format("control.free: '{}' is not a shape coordinate (r)", f.text));
      continue;
    }
    std::string given;
    if (names_it(c.target, f.text)) given = "control.target";
    if (names_it(c.pbvc.target, f.text)) given = "control.pbvc.target";
    if (names_it(c.pbsc.target, f.text)) given = "control.pbsc.target";
    if (c.pbvc.profile.count(f.text)) given = "control.pbvc.profile";
    for (const auto& element : c.pbsc.switching)
      if (element.count(f.text)) given = "control.pbsc.switching";
    if (!given.empty()) {
      error(f.where,
            fmt::format("control.free: '{}' is also given a value in {}; a free coordinate has none", f.text, given));
      continue;
    }
    for (unsigned i : idx) {
      const ex x = model_.r[i - ns].symbol;
      std::string entry;
      for (unsigned a = 0; a < model_.n() && entry.empty(); ++a)
        for (unsigned b = 0; b < model_.n() && entry.empty(); ++b)
          if (model_.M(a, b).has(x)) entry = fmt::format("M[{},{}]", a + 1, b + 1);
      for (unsigned a = 0; a < model_.p() && entry.empty(); ++a)
        for (unsigned b = 0; b < ns && entry.empty(); ++b)
          if (model_.constraint_s(a, b).has(x)) entry = fmt::format("As[{},{}]", a + 1, b + 1);
      if (!entry.empty()) {
        error(f.where, fmt::format("control.free: '{}' enters {}: Ds, Hs and Theorem 3's switching manifolds depend "
                                   "on it, so it must be regulated (give it a target instead)",
                                   model_.r[i - ns].name, entry));
        break;
      }
      goal.r_free[i - ns] = true;
    }
  }
}

// ϕs = k/2 (s - o)ᵀ (L ⊗ I)(s - o), eq. (36), written as k/2 Σ_edges |(p_i - o_i) - (p_j - o_j)|².
void Builder::formation_potential(const Formation& f) {
  const int N = model_.agent_count;
  if (N < 2) {
    error(f.where, "a formation potential needs agents.count of at least 2");
    return;
  }
  std::vector<unsigned> position;
  for (const auto& name : f.position) {
    for (const auto& other : f.position)
      if (&other != &name && other.text == name.text) {
        error(name.where, fmt::format("formation position '{}' is listed twice", name.text));
        return;
      }
    unsigned j = 0;
    while (j < t_.s.size() && t_.s[j].name != name.text) ++j;
    if (j == t_.s.size()) {
      error(name.where,
            fmt::format("formation position '{}' is not a constrained coordinate of the agent model", name.text));
      return;
    }
    position.push_back(j);
  }
  if (static_cast<int>(f.offsets.size()) != N) {
    error(f.where, fmt::format("formation offsets: {} given for {} agents", f.offsets.size(), N));
    return;
  }
  std::vector<std::pair<int, int>> edges;
  if (f.graph == "ring") {
    for (int k = 0; k < N; ++k)
      if (N > 2 || k == 0) edges.emplace_back(k, (k + 1) % N);
  } else if (f.graph == "path") {
    for (int k = 0; k + 1 < N; ++k) edges.emplace_back(k, k + 1);
  } else if (f.graph == "complete") {
    for (int i = 0; i < N; ++i)
      for (int j = i + 1; j < N; ++j) edges.emplace_back(i, j);
  } else {
    for (const auto& [i, j] : f.edges) {
      if (i < 1 || j < 1 || i > N || j > N || i == j) {
        error(f.where, fmt::format("formation edge [{}, {}] must join two different agents among 1..{}", i, j, N));
        return;
      }
      edges.emplace_back(i - 1, j - 1);
    }
  }
  const SymbolTable table = constants_table();
  ex gain;
  std::vector<std::vector<ex>> offset(N);
  try {
    gain = parse_expression(f.gain, table);
    for (int k = 0; k < N; ++k)
      for (const auto& o : f.offsets[k]) offset[k].push_back(parse_expression(o, table));
  } catch (const SpecError& e) {
    errors_.push_back(e);
    return;
  }
  const unsigned ns = static_cast<unsigned>(t_.s.size());
  ex sum = 0;
  for (const auto& [i, j] : edges)
    for (std::size_t c = 0; c < position.size(); ++c) {
      const ex zi = model_.s[i * ns + position[c]].symbol - offset[i][c];
      const ex zj = model_.s[j * ns + position[c]].symbol - offset[j][c];
      sum += GiNaC::pow(zi - zj, 2);
    }
  model_.control.phi_s = gain / 2 * sum;
  model_.control.phi_s_origin = fmt::format("formation (eq. 36), {} graph, {} edges", f.graph, edges.size());
}

}  // namespace model_building

}  // namespace pcdgen
