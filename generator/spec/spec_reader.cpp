#include "spec/spec_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <string_view>

#include "io/content_hash.hpp"
#include "io/text.hpp"
#include "spec/control_block.hpp"
#include "spec/limits.hpp"
#include "spec/traction_block.hpp"
#include "spec/units_block.hpp"
#include "spec/yaml_reader.hpp"

namespace pcdgen {
namespace {

// actuation.actuators: input -> {torque_limit, gear_ratio, stall_torque, no_load_speed, lag, delay}.
// Whether each key names an input is checked by build_model, once agents are indexed.
std::vector<ActuatorSpec> read_actuators(const YamlReader& rd, const YAML::Node& n) {
  rd.expect_map(n, "actuation.actuators");
  std::vector<ActuatorSpec> out;
  std::set<std::string> seen;
  for (const auto& item : n) {
    ActuatorSpec a;
    a.input = rd.unique_key(item.first, seen, "actuation.actuators");
    const std::string what = "actuation.actuators." + a.input.text;
    const YAML::Node& v = item.second;
    read_number_fields(rd, v, what, actuator_fields, a.actuator, {}, {"delay"});
    // ω0 only scales the torque–speed line G·τs·(1 − G|ω|/ω0); without τs it means nothing.
    if (a.actuator.has("no_load_speed") && !a.actuator.has("stall_torque"))
      rd.fail(v["no_load_speed"], "'" + what + ".no_load_speed' needs a stall_torque (the motor's torque-speed line)");
    // The DC-motor model needs the whole line and the current scale; either key alone does nothing.
    for (const char* key : {"stall_current", "current_limit"})
      if (a.actuator.has(key))
        for (const char* needed : {"stall_torque", "no_load_speed", "stall_current", "current_limit"})
          if (!a.actuator.has(needed))
            rd.fail(v[key], "'" + what + "." + key + "' needs " + needed +
                                " (the DC-motor model: stall_torque, no_load_speed, stall_current, current_limit)");
    if (const auto d = v["delay"]) {
      const double x = rd.number(d, what + ".delay");
      if (x != std::floor(x) || x < 0 || x > max_actuator_delay)
        rd.fail(d, "'" + what + ".delay' must be a whole number of control samples between 0 and " +
                       std::to_string(max_actuator_delay));
      a.actuator.value.delay = static_cast<int>(x);
      a.actuator.given.insert("delay");
    }
    out.push_back(std::move(a));
  }
  return out;
}

Simulation read_simulation(const YamlReader& rd, const YAML::Node& n) {
  rd.expect_map(n, "simulation");
  rd.check_keys(n, {"q0", "dq0", "t_final", "dt", "control_rate", "realism"}, "'simulation'");
  Simulation s;
  s.present = true;
  s.where = rd.at(n);
  if (n["q0"]) s.q0 = rd.values_by_name(n["q0"], "simulation.q0");
  if (const auto dq0 = n["dq0"]) {
    if (!(dq0.IsScalar() && dq0.Scalar() == "zero")) s.dq0 = rd.values_by_name(dq0, "simulation.dq0");
  }
  if (n["t_final"]) s.t_final = rd.number(n["t_final"], "simulation.t_final");
  if (n["dt"]) s.dt = rd.number(n["dt"], "simulation.dt");
  if (n["control_rate"]) s.control_rate = rd.number(n["control_rate"], "simulation.control_rate");
  if (const auto r = n["realism"]) {
    read_number_fields(rd, r, "simulation.realism", realism_fields, s.realism);
    s.realism.value.enabled = true;
    // u_max: 0 is no saturation, as on the simulator's command line.
    if (s.realism.has("u_max")) set_realism_field(s.realism.value, &RealismSettings::u_max, s.realism.value.u_max);
  }
  return s;
}

DesignSpec read_design(const YamlReader& rd, const YAML::Node& n) {
  rd.expect_map(n, "design");
  rd.check_keys(n, {"points", "window", "vary"}, "'design'");
  DesignSpec d;
  d.present = true;
  d.where = rd.at(n);
  if (const auto p = n["points"]) {
    d.points = rd.integer(p, "design.points");
    if (*d.points < 1 || *d.points > 64) rd.fail(p, "'design.points' must be between 1 and 64");
  }
  if (n["window"]) d.window = rd.positive(n["window"], "design.window");
  if (const auto v = n["vary"]) {
    rd.expect_map(v, "design.vary");
    std::set<std::string> seen;
    for (const auto& item : v) {
      DesignRange range{rd.unique_key(item.first, seen, "design.vary"), 0, 0};
      const std::string what = "design.vary." + range.name.text;
      if (!item.second.IsSequence() || item.second.size() != 2)
        rd.fail(item.second, "'" + what + "' must be a range [lower, upper]");
      range.lower = rd.number(item.second[0], what + " lower end");
      range.upper = rd.number(item.second[1], what + " upper end");
      if (!(range.lower < range.upper)) rd.fail(item.second, "'" + what + "' must have lower < upper");
      d.vary.push_back(range);
    }
  }
  return d;
}

// coordinates: {s: [...], r: [...], angles: [...]}; s may not be empty (the constraint acts on s);
// angles, if given, names shape coordinates, each once.
void read_coordinates(const YamlReader& rd, const YAML::Node& root, Spec& spec) {
  if (!root["coordinates"]) rd.fail(root, "missing required key 'coordinates' ({s: [...], r: [...]})");
  const YAML::Node coords = root["coordinates"];
  rd.expect_map(coords, "coordinates");
  rd.check_keys(coords, {"s", "r", "angles"}, "'coordinates'");
  if (!coords["s"] || !coords["r"]) rd.fail(coords, "'coordinates' needs both 's' (constrained) and 'r' (shape) lists");
  spec.s = rd.names(coords["s"], "coordinates.s");
  spec.r = rd.names(coords["r"], "coordinates.r");
  if (spec.s.empty()) rd.fail(coords["s"], "'coordinates.s' is empty: the constraint acts on s");
  if (!coords["angles"]) return;
  spec.angles = rd.names(coords["angles"], "coordinates.angles");
  for (std::size_t i = 0; i < spec.angles->size(); ++i) {
    const Name& a = (*spec.angles)[i];
    if (std::none_of(spec.r.begin(), spec.r.end(), [&](const Name& r) { return r.text == a.text; }))
      throw SpecError(a.where, "'coordinates.angles' names '" + a.text +
                                   "', which is not a shape coordinate (r): only shape coordinates are compared "
                                   "modulo 2π; ϕs decides how s is compared");
    for (std::size_t j = 0; j < i; ++j)
      if ((*spec.angles)[j].text == a.text)
        throw SpecError(a.where, "'" + a.text + "' is listed twice in 'coordinates.angles'");
  }
}

// The inertia: exactly one of kinetic_energy (M is derived from it) and inertia_matrix (rows).
void read_inertia(const YamlReader& rd, const YAML::Node& root, Spec& spec) {
  const bool has_ke = static_cast<bool>(root["kinetic_energy"]);
  const bool has_m = static_cast<bool>(root["inertia_matrix"]);
  if (has_ke == has_m) rd.fail(root, "give exactly one of 'kinetic_energy' and 'inertia_matrix'");
  if (has_ke) spec.kinetic_energy = rd.expr(root["kinetic_energy"], "kinetic_energy");
  if (has_m) {
    const YAML::Node m = root["inertia_matrix"];
    rd.expect_list(m, "inertia_matrix");
    spec.inertia_where = rd.at(m);
    std::vector<std::vector<ExprText>> rows;
    for (const auto& row : m) rows.push_back(rd.exprs(row, "inertia_matrix row"));
    spec.inertia_matrix = rows;
  }
}

// actuation: inputs, tau (a list, s then r, or coordinate -> expression) and actuators.
Actuation read_actuation(const YamlReader& rd, const YAML::Node& act) {
  rd.expect_map(act, "actuation");
  rd.check_keys(act, {"inputs", "tau", "actuators"}, "'actuation'");
  Actuation out;
  out.where = rd.at(act);
  if (act["inputs"]) out.inputs = rd.names(act["inputs"], "actuation.inputs");
  if (const auto tau = act["tau"]) {
    if (tau.IsMap()) {
      std::set<std::string> seen;
      for (const auto& item : tau) {
        const Name key = rd.unique_key(item.first, seen, "actuation.tau");
        out.tau_by_name.emplace(key.text, rd.expr(item.second, "actuation.tau." + key.text));
      }
    } else {
      out.tau = rd.exprs(tau, "actuation.tau");
    }
  }
  if (act["actuators"]) out.actuators = read_actuators(rd, act["actuators"]);
  return out;
}

// bounds: coordinate -> [lower, upper].
std::map<std::string, Bound> read_bounds(const YamlReader& rd, const YAML::Node& b) {
  rd.expect_map(b, "bounds");
  std::map<std::string, Bound> out;
  std::set<std::string> seen;
  for (const auto& item : b) {
    const Name key = rd.unique_key(item.first, seen, "bounds");
    rd.expect_list(item.second, "bounds." + key.text);
    if (item.second.size() != 2) rd.fail(item.second, "a bound is a pair [lower, upper]");
    out[key.text] = {rd.expr(item.second[0], "bounds." + key.text), rd.expr(item.second[1], "bounds." + key.text)};
  }
  return out;
}

// agents: count (within the limit) and parameters that differ per agent, one value per agent.
Agents read_agents(const YamlReader& rd, const YAML::Node& a) {
  rd.expect_map(a, "agents");
  rd.check_keys(a, {"count", "parameters"}, "'agents'");
  Agents out;
  out.where = rd.at(a);
  if (!a["count"]) rd.fail(a, "'agents' needs 'count'");
  out.count = rd.integer(a["count"], "agents.count");
  if (out.count < 1) rd.fail(a["count"], "'agents.count' must be at least 1");
  if (out.count > spec_limits().agents)
    rd.fail(a["count"],
            "'agents.count' = " + std::to_string(out.count) + " is beyond the limit " + limit_hint("agents"));
  if (const auto p = a["parameters"]) {
    rd.expect_map(p, "agents.parameters");
    std::set<std::string> seen;
    for (const auto& item : p) {
      const Name key = rd.unique_key(item.first, seen, "agents.parameters");
      rd.expect_list(item.second, "agents.parameters." + key.text);
      std::vector<double> values;
      for (const auto& v : item.second) values.push_back(rd.number(v, "agents.parameters." + key.text));
      if (static_cast<int>(values.size()) != out.count)
        rd.fail(item.second, "'agents.parameters." + key.text + "' has " + std::to_string(values.size()) +
                                 " values for " + std::to_string(out.count) + " agents");
      out.parameters[key.text] = values;
      out.parameter_where[key.text] = rd.at(item.first);
    }
  }
  return out;
}

std::vector<std::string> plant_names(const std::vector<Name>& a, const std::vector<Name>& b) {
  std::vector<std::string> out;
  for (const auto* list : {&a, &b})
    for (const Name& n : *list) out.push_back(n.text);
  return out;
}

// The top-level sections in the order their errors are reported.
Spec read_document(const YamlReader& rd, const YAML::Node& root) {
  if (!root.IsMap())
    throw SpecError({rd.file(), 1, 1},
                    "a spec file is a YAML mapping (system:, coordinates:, ...), not " + std::string(kind_name(root)));
  rd.check_keys(
      root,
      {"system", "description", "parameters", "coordinates", "kinetic_energy", "inertia_matrix", "potential_energy",
       "constraints", "actuation", "bounds", "agents", "control", "simulation", "design", "plant", "traction", "units"},
      "the spec");
  Spec spec;
  spec.file = rd.file();
  if (!root["system"]) rd.fail(root, "missing required key 'system' (the system's name)");
  spec.system = rd.name(root["system"], "system");
  if (root["description"]) spec.description = rd.scalar_text(root["description"], "description");
  if (root["parameters"]) read_parameters(rd, root["parameters"], spec.parameters, "parameters");
  read_coordinates(rd, root, spec);
  read_inertia(rd, root, spec);
  if (root["potential_energy"]) spec.potential_energy = rd.expr(root["potential_energy"], "potential_energy");
  if (!root["constraints"]) rd.fail(root, "missing required key 'constraints' (Pfaffian rows, each = 0)");
  spec.constraints = rd.exprs(root["constraints"], "constraints");
  if (root["actuation"]) spec.actuation = read_actuation(rd, root["actuation"]);
  if (root["bounds"]) spec.bounds = read_bounds(rd, root["bounds"]);
  if (root["agents"]) spec.agents = read_agents(rd, root["agents"]);
  if (root["control"]) spec.control = read_control(rd, root["control"]);
  if (root["simulation"]) spec.simulation = read_simulation(rd, root["simulation"]);
  if (root["design"]) spec.design = read_design(rd, root["design"]);
  if (root["plant"])
    spec.plant = read_plant_block(rd, root["plant"], plant_names(spec.s, spec.r),
                                  plant_names(spec.actuation.inputs, {}), spec.agents.count);
  if (root["traction"]) spec.traction = read_traction_block(rd, root["traction"]);
  if (root["units"]) spec.units = read_units_block(rd, root["units"]);
  return spec;
}

// Names a spec may not declare, each group with the reason.
// clang-format off
constexpr std::array reserved_words = std::to_array<std::string_view>({
    // The expression language: its functions and the time t.
    "sin", "cos", "tan", "exp", "log", "sqrt", "pi", "t",
    // C++ keywords and alternative tokens: names become identifiers of the generated code.
    "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break", "case", "catch",
    "char", "class", "compl", "concept", "const", "consteval", "constexpr", "constinit", "const_cast", "continue",
    "co_await", "co_return", "co_yield", "decltype", "default", "delete", "do", "double", "dynamic_cast", "else",
    "enum", "explicit", "export", "extern", "false", "float", "for", "friend", "goto", "if", "inline", "int", "long",
    "mutable", "namespace", "new", "noexcept", "not", "not_eq", "nullptr", "operator", "or", "or_eq", "private",
    "protected", "public", "register", "reinterpret_cast", "requires", "return", "short", "signed", "sizeof",
    "static", "static_assert", "static_cast", "struct", "switch", "template", "this", "thread_local", "throw",
    "true", "try", "typedef", "typeid", "typename", "union", "unsigned", "using", "virtual", "void", "volatile",
    "wchar_t", "while", "xor", "xor_eq",
    // Python keywords and constants: reports print expressions that sympy parses.
    "lambda", "def", "None", "True", "False", "in", "is", "pass", "yield", "import", "from", "with", "as", "assert",
    "del", "elif", "except", "finally", "global", "nonlocal", "raise", "await", "async",
});
// clang-format on

}  // namespace

std::string name_problem(const std::string& name) {
  if (name.empty()) return "it is empty";
  if (!std::isalpha(static_cast<unsigned char>(name[0]))) return "a name starts with a letter";
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return "a name has only letters, digits and '_'";
  if (name.size() > 64) return "a name has at most 64 characters";
  if (std::find(reserved_words.begin(), reserved_words.end(), name) != reserved_words.end())
    return "'" + name + "' is a reserved word";
  if (name.find("__") != std::string::npos || name.back() == '_')
    return "names with '__' or a trailing '_' are reserved for generated code";
  return "";
}

namespace {

// A spec is UTF-8 text: a stray byte would otherwise reach the JSON writer (which rejects it) or
// the generated code. The first invalid byte is located (1-based line, column in bytes).
void check_utf8(const std::string& text, const std::string& file) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    std::size_t length = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    bool valid = length > 0 && i + length <= text.size() && !(b == 0xC0 || b == 0xC1 || b > 0xF4);
    for (std::size_t k = 1; valid && k < length; ++k) valid = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (valid && length == 3) {  // no overlong forms, no surrogates
      const auto c = static_cast<unsigned char>(text[i + 1]);
      valid = !(b == 0xE0 && c < 0xA0) && !(b == 0xED && c >= 0xA0);
    }
    if (valid && length == 4) {
      const auto c = static_cast<unsigned char>(text[i + 1]);
      valid = !(b == 0xF0 && c < 0x90) && !(b == 0xF4 && c >= 0x90);
    }
    if (!valid) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", b);
      throw SpecError({file, line, column},
                      std::string("invalid UTF-8 byte ") + hex + ": a spec file must be UTF-8 text");
    }
    if (b == '\n')
      ++line, column = 1;
    else
      ++column;
    i += length;
  }
}

}  // namespace

Spec read_spec_text(const std::string& text, const std::string& file) {
  check_utf8(text, file);
  const YamlReader rd(file, text);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw SpecError({file, e.mark.line + 1, e.mark.column + 1}, "YAML syntax error: " + e.msg);
  }
  try {
    Spec spec = read_document(rd, root);
    spec.source = text;
    spec.content_hash = content_hash(text);
    return spec;
  } catch (const YAML::Exception& e) {  // e.g. duplicate or malformed nodes
    throw SpecError({file, e.mark.line + 1, e.mark.column + 1}, e.msg);
  }
}

Spec read_spec_file(const std::string& path) { return read_spec_text(read_bounded_file(path, "spec"), path); }

}  // namespace pcdgen
