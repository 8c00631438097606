// Names: declared ones unique, indexed ones (x1, m2) distinct; the symbol tables each part of a
// spec is parsed with; spec keys (a coordinate, or a model name for every agent) -> coordinates.
#include "model/builder.hpp"

#include <fmt/format.h>

#include "symbolic/text.hpp"

namespace pcdgen {
namespace model_building {

// Every declared name is unique across parameters, coordinates, inputs and gains, and no
// velocity name d<coordinate> collides with a declared name.
void Builder::check_names() {
  std::map<std::string, SourceLocation> seen;
  auto declare = [&](const Name& n, const std::string& kind) {
    auto [it, fresh] = seen.emplace(n.text, n.where);
    if (!fresh) {
      bool both = false;
      for (const auto& a : spec_.s)
        for (const auto& b : spec_.r) both |= a.text == n.text && b.text == n.text;
      error(n.where, both ? fmt::format("'{}' is listed in both coordinates.s and coordinates.r", n.text)
                          : fmt::format("{} '{}' is declared twice (first at {})", kind, n.text, it->second.str()));
    }
  };
  for (const auto& p : spec_.parameters) declare(p.name, "parameter");
  for (const auto& c : spec_.s) declare(c, "coordinate");
  for (const auto& c : spec_.r) declare(c, "coordinate");
  for (const auto& u : spec_.actuation.inputs) declare(u, "input");
  for (const auto& g : spec_.control.gains) declare(g.name, "gain");
  for (const auto& [name, _] : spec_.control.gain_lists) declare({name, spec_.control.where}, "gain");
  auto velocity_clash = [&](const Name& c) {
    const std::string v = "d" + c.text;
    if (seen.count(v))
      error(seen[v], fmt::format("'{}' is the velocity name of coordinate '{}' (velocities are "
                                 "named d<coordinate>); rename one of them",
                                 v, c.text));
  };
  for (const auto& c : spec_.s) velocity_clash(c);
  for (const auto& c : spec_.r) velocity_clash(c);
  for (const auto& [name, where] : spec_.agents.parameter_where) {
    bool known = false;
    for (const auto& p : spec_.parameters) known |= p.name.text == name;
    if (!known) error(where, fmt::format("agents.parameters: '{}' is not a parameter", name));
  }
  if (spec_.agents.count == 0 && !spec_.agents.parameters.empty())
    error(spec_.agents.where, "agents.parameters needs agents.count");
  if (spec_.agents.count > 0) {
    // Indexed names (x1, m2, ...) must not collide with declared names either.
    for (const auto& [name, where] : seen)
      for (int k = 1; k <= spec_.agents.count; ++k)
        if (seen.count(name + std::to_string(k)))
          error(seen[name + std::to_string(k)],
                fmt::format("'{}{}' collides with the name of agent {}'s '{}'", name, k, k, name));
  }
}

void Builder::make_template_symbols() {
  auto make = [](const Name& n) { return NamedSymbol{n.text, GiNaC::symbol(n.text), n.where}; };
  for (const auto& c : spec_.s) {
    t_.s.push_back(make(c));
    t_.ds.push_back(make({"d" + c.text, c.where}));
  }
  for (const auto& c : spec_.r) {
    t_.r.push_back(make(c));
    t_.dr.push_back(make({"d" + c.text, c.where}));
  }
  for (const auto& u : spec_.actuation.inputs) t_.inputs.push_back(make(u));
  for (const auto& p : spec_.parameters) {
    ParameterSymbol par;
    par.name = make(p.name), par.value = p.value, par.unit = p.unit, par.description = p.description;
    par.spread = p.spread;
    if (p.uncertain) {
      par.uncertain = true;
      par.lower = p.uncertain->lower, par.upper = p.uncertain->upper, par.fraction = p.uncertain->fraction;
      par.uncertain_where = p.uncertain->where;
      set_uncertain_bounds(par);
    }
    t_.parameters.push_back(std::move(par));
  }
}

// After stacking, every symbol name (x3, dx3, m3, u_left3, gains) is distinct.
void Builder::check_global_names() {
  std::map<std::string, SourceLocation> seen;
  auto check = [&](const NamedSymbol& n) {
    auto [it, fresh] = seen.emplace(n.name, n.where);
    if (!fresh)
      error(n.where,
            fmt::format("the name '{}' arises twice once agents are indexed (also from {})", n.name, it->second.str()));
  };
  for (const auto* group : {&model_.s, &model_.r, &model_.ds, &model_.dr, &model_.inputs})
    for (const auto& c : *group) check(c);
  for (const auto& p : model_.parameters) check(p.name);
  for (const auto& g : model_.control.gains) check(g.name);
}

std::function<std::string(const std::string&)> Builder::explainer(bool inputs_allowed) const {
  return [this, inputs_allowed](const std::string& name) -> std::string {
    for (const auto& u : spec_.actuation.inputs)
      if (u.text == name && !inputs_allowed) return "inputs may appear only in actuation.tau";
    for (const auto& g : spec_.control.gains)
      if (g.name.text == name) return "control gains may appear in the control block and bounds, not in the model";
    if (name.size() > 1 && name[0] == 'd') {
      std::string coords;
      for (const auto& c : spec_.s) coords += (coords.empty() ? "" : ", ") + c.text;
      for (const auto& c : spec_.r) coords += ", " + c.text;
      return fmt::format(
          "a velocity that matches no coordinate: there is no coordinate '{}'; "
          "velocities are named d<coordinate>, here d of: {}",
          name.substr(1), coords);
    }
    return "";
  };
}

std::function<std::string(const std::string&)> Builder::stacked_explainer(bool coordinates) const {
  return [this, coordinates](const std::string& name) -> std::string {
    const int N = model_.agent_count;
    if (N == 0) return "";
    bool per_agent = spec_.agents.parameters.count(name) > 0;
    if (coordinates)
      for (const auto* group : {&t_.s, &t_.r, &t_.ds, &t_.dr})
        for (const auto& c : *group) per_agent |= c.name == name;
    if (!per_agent) return "";
    return N == 1 ? fmt::format("'{}' is per agent: with 1 agent its stacked name is {}1", name, name)
                  : fmt::format("'{}' is per agent: with {} agents the stacked names are {}1 … {}{}", name, N, name,
                                name, N);
  };
}

SymbolTable Builder::template_table(bool with_inputs) const {
  SymbolTable table;
  for (const auto* group : {&t_.s, &t_.r, &t_.ds, &t_.dr})
    for (const auto& c : *group) table.symbols[c.name] = c.symbol;
  for (const auto& p : t_.parameters) table.symbols[p.name.name] = p.name.symbol;
  if (with_inputs)
    for (const auto& u : t_.inputs) table.symbols[u.name] = u.symbol;
  table.explain_unknown = explainer(with_inputs);
  return table;
}

GiNaC::exmap Builder::template_parameter_values() const {
  GiNaC::exmap values;
  for (const auto& p : t_.parameters) values[p.name.symbol] = GiNaC::numeric(p.value);
  return values;
}

std::vector<ex> Builder::template_velocities() const {
  std::vector<ex> v;
  for (const auto& c : t_.ds) v.push_back(c.symbol);
  for (const auto& c : t_.dr) v.push_back(c.symbol);
  return v;
}

std::string Builder::velocity_list(const ex& e) const {
  std::string out;
  for (const auto& v : template_velocities())
    if (e.has(v)) out += (out.empty() ? "" : ", ") + to_text(v);
  return out;
}

// Parameters and gains only: for targets, bounds, gains and offsets.
SymbolTable Builder::constants_table() const {
  SymbolTable table;
  for (const auto& p : model_.parameters) table.symbols[p.name.name] = p.name.symbol;
  for (const auto& g : model_.control.gains) table.symbols[g.name.name] = g.name.symbol;
  table.explain_unknown = stacked_explainer(false);
  return table;
}

SymbolTable Builder::global_table(bool coordinates, bool with_time) const {
  SymbolTable table = constants_table();
  if (coordinates) {
    for (const auto* group : {&model_.s, &model_.r, &model_.ds, &model_.dr})
      for (const auto& c : *group) table.symbols[c.name] = c.symbol;
  }
  if (with_time) table.symbols["t"] = model_.time;
  table.explain_unknown = stacked_explainer(coordinates);
  return table;
}

// Indices of the (global) coordinates a spec key names: a global name, or (multi-agent) a
// model name standing for that coordinate of every agent.
std::vector<unsigned> Builder::coordinates_named(const std::string& key, bool shape_only) const {
  std::vector<unsigned> out;
  const unsigned n = model_.n();
  for (unsigned i = shape_only ? model_.ns() : 0; i < n; ++i) {
    const std::string& name = model_.coordinate_name(i);
    if (name == key) out.push_back(i);
  }
  if (!out.empty() || model_.agent_count == 0) return out;
  const unsigned ns = static_cast<unsigned>(t_.s.size()), nr = static_cast<unsigned>(t_.r.size());
  for (unsigned j = 0; j < ns && !shape_only; ++j)
    if (t_.s[j].name == key)
      for (int k = 0; k < model_.agent_count; ++k) out.push_back(k * ns + j);
  for (unsigned j = 0; j < nr; ++j)
    if (t_.r[j].name == key)
      for (int k = 0; k < model_.agent_count; ++k) out.push_back(model_.ns() + k * nr + j);
  return out;
}

// name -> value(s) for coordinates, expanded to one expression per coordinate.
std::vector<ex> Builder::coordinate_values(const std::map<std::string, AgentValues>& given, const std::string& what,
                                           const std::vector<ex>& defaults, std::vector<bool>* given_mask,
                                           bool shape_only) {
  std::vector<ex> out = defaults;
  const SymbolTable table = constants_table();
  for (const auto& [key, values] : given) {
    const auto idx = coordinates_named(key, shape_only);
    if (idx.empty()) {
      error(values.where, fmt::format("{}: '{}' is not a {}coordinate", what, key, shape_only ? "shape " : ""));
      continue;
    }
    if (values.values.size() != 1 && values.values.size() != idx.size()) {
      error(values.where, fmt::format("{}.{}: give one value or one per agent ({}), not {}", what, key, idx.size(),
                                      values.values.size()));
      continue;
    }
    for (std::size_t j = 0; j < idx.size(); ++j) {
      const ExprText& text = values.values[values.values.size() == 1 ? 0 : j];
      try {
        out[idx[j] - (shape_only ? model_.ns() : 0)] = parse_expression(text, table);
        if (j == 0 || values.values.size() > 1)
          check_defined(out[idx[j] - (shape_only ? model_.ns() : 0)], text.where, true);
        if (given_mask) (*given_mask)[idx[j]] = true;
      } catch (const SpecError& e) {
        errors_.push_back(e);
      }
    }
  }
  return out;
}

// Each uncertain parameter's value (each agent's) lies within its bounds: the controller's nominal
// value is a possible truth.
void Builder::check_uncertain_parameters() {
  for (const auto& p : model_.parameters)
    if (p.uncertain && !(p.lower <= p.value && p.value <= p.upper))
      error(p.uncertain_where, fmt::format("parameter '{}' = {} lies outside its uncertain bounds [{}, {}]",
                                           p.name.name, p.value, p.lower, p.upper));
}

}  // namespace model_building

}  // namespace pcdgen
