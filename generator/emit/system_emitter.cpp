#include "emit/system_emitter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <stdexcept>

#include "emit/agent_loop.hpp"
#include "emit/allocation.hpp"
#include "emit/edge_loop.hpp"
#include "emit/function_body.hpp"
#include "emit/mangle.hpp"
#include "emit/template_renderer.hpp"
#include "emit/traction_terms.hpp"
#include "io/text.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;
namespace mstch = kainjow::mustache;

bool is_list_gain(const std::string& name) { return name == "bs" || name == "kp" || name == "kd"; }

// An agent's copy of a template parameter (m → m3 for agent 3) is entry 2 of the array Params::p_m:
// the agents' values of one parameter side by side, so generated loops over agents index them.
std::string template_parameter_name(const ParameterSymbol& p) {
  return p.name.name.substr(0, p.name.name.size() - std::to_string(p.agent).size());
}
std::string parameter_access(const ParameterSymbol& p) {
  if (p.agent == 0) return parameter_field(p.name.name);
  return fmt::format("{}[{}]", parameter_field(template_parameter_name(p)), p.agent - 1);
}

// The C++ names of every spec symbol, mangled per kind (emit/mangle.hpp), so no spec name can
// collide with a macro, a keyword or generated code.
struct Names {
  std::vector<InputBinding> q_inputs, dq_inputs;
  CppNames fixed;
  // Stacked agents (Sec. V-C), 0 without: the agent of each coordinate, admissible velocity and
  // input, so that bodies can be emitted as one agent's terms in a loop (emit/agent_loop.hpp).
  int agents = 0;
  std::size_t ur_offset = 0;  // ur(i) is v(nu + i)
  std::vector<int> coordinate_agent, velocity_agent, input_agent;
  AgentOf parameter_agent;
  // The angles: the coordinates whose sin or cos the stage bodies use (Model::angles). Those
  // bodies read sin q_i and cos q_i as given (trig.sin(k), trig.cos(k)), so that an RK4 stage can
  // rotate the sample's values by the stage's small increment instead of calling sin and cos
  // (runtime/pcdgen/angles.hpp).
  std::vector<unsigned> angles;
  GiNaC::exmap to_given_trig;  // sin q_i → sin{k}, cos q_i → cos{k}
  std::vector<InputBinding> trig_inputs;

  Names(const Model& model, const Decomposition& d, const ControlTerms& control, const EmitChoices& choices) {
    if (model.agent_count >= 2 && !choices.unrolled_agents) set_agents(model, d);
    for (unsigned i = 0; i < model.n(); ++i) {
      const NamedSymbol& c = i < model.ns() ? model.s[i] : model.r[i - model.ns()];
      const NamedSymbol& v = i < model.ns() ? model.ds[i] : model.dr[i - model.ns()];
      q_inputs.push_back({c.symbol, coordinate_local(c.name), fmt::format("q({})", i)});
      dq_inputs.push_back({v.symbol, velocity_local(v.name), fmt::format("dq({})", i)});
    }
    for (const auto& p : model.parameters) fixed[p.name.symbol] = "P." + parameter_access(p);
    // bs, kp and kd are the runtime's diagonal gains (Gains::bs, ...), given as one scalar.
    for (const auto& g : model.control.gains)
      fixed[g.name.symbol] = is_list_gain(g.name.name) ? "G." + g.name.name + "[0]" : "G." + gain_field(g.name.name);
    fixed[model.time] = "t";
    set_angles(model, d, control);
  }

  void set_agents(const Model& model, const Decomposition& d) {
    agents = model.agent_count;
    ur_offset = d.S.cols() - model.nr();
    const unsigned N = static_cast<unsigned>(agents), ns = model.ns() / N, nr = model.nr() / N;
    for (unsigned i = 0; i < model.n(); ++i)
      coordinate_agent.push_back(static_cast<int>(i < model.ns() ? i / ns : (i - model.ns()) / nr));
    // An admissible velocity belongs to an agent when its column of S moves that agent alone.
    velocity_agent.assign(d.S.cols(), -2);
    for (unsigned i = 0; i < d.S.rows(); ++i)
      for (unsigned j = 0; j < d.S.cols(); ++j) {
        if (is_zero_exactly(d.S(i, j))) continue;
        int& a = velocity_agent[j];
        a = a == -2 || a == coordinate_agent[i] ? coordinate_agent[i] : -1;
      }
    const unsigned ni = static_cast<unsigned>(model.inputs.size()) / N;
    for (unsigned k = 0; k < model.inputs.size(); ++k) input_agent.push_back(static_cast<int>(k / ni));
    for (const auto& p : model.parameters)
      if (p.agent > 0) parameter_agent[p.name.symbol] = p.agent - 1;
  }

  // The coordinates whose sin or cos occurs in what the stage bodies compute: S (and Ds, β), the
  // dynamic terms, B, τ0, ∂V/∂q and SᵀB. One pass over their nonzero entries: at 256 robots they
  // hold millions of entries, almost all zero.
  void set_angles(const Model& model, const Decomposition& d, const ControlTerms& c) {
    std::map<ex, unsigned, GiNaC::ex_is_less> coordinate_index;
    for (unsigned i = 0; i < model.n(); ++i) coordinate_index[q_inputs[i].symbol] = i;
    std::set<unsigned> found;
    const auto collect = [&](const ex& e) {
      if (GiNaC::is_a<GiNaC::numeric>(e)) return;
      GiNaC::exset calls;
      e.find(GiNaC::sin(GiNaC::wild()), calls);
      e.find(GiNaC::cos(GiNaC::wild()), calls);
      for (const ex& call : calls)
        if (const auto it = coordinate_index.find(call.op(0)); it != coordinate_index.end()) found.insert(it->second);
    };
    for (const matrix* m :
         {&d.S, &d.Ds, &d.beta, &d.Hs, &d.Hr, &d.Qs, &d.Qr, &d.Qsr, &d.Qrs, &c.B, &c.tau0, &c.grad_V, &c.StB})
      for (unsigned i = 0; i < m->rows(); ++i)
        for (unsigned j = 0; j < m->cols(); ++j) collect((*m)(i, j));
    for (const unsigned i : found) {  // in coordinate order
      const ex& x = q_inputs[i].symbol;
      const auto k = static_cast<unsigned>(angles.size());
      angles.push_back(i);
      const GiNaC::symbol sin_k(angle_sin_local(k)), cos_k(angle_cos_local(k));
      to_given_trig[GiNaC::sin(x)] = sin_k;
      to_given_trig[GiNaC::cos(x)] = cos_k;
      trig_inputs.push_back({sin_k, angle_sin_local(k), fmt::format("trig.sin({})", k)});
      trig_inputs.push_back({cos_k, angle_cos_local(k), fmt::format("trig.cos({})", k)});
    }
  }

  // b with sin q_i and cos q_i of every angle read from the given trig instead of computed.
  void use_given_trig(FunctionBody& b) const {
    if (angles.empty()) return;
    for (auto& o : b.outputs) o.value = o.value.subs(to_given_trig);
    b.inputs.insert(b.inputs.end(), trig_inputs.begin(), trig_inputs.end());
  }

  // The agent of each agent-specific symbol of b, from where its inputs read (q(i), v(j), u(k), ...).
  AgentOf agent_of(const FunctionBody& b) const {
    AgentOf out = parameter_agent;
    static const std::regex source(R"(^(q|dq|v|dv|u|rhs|us|ur|c\.inverse_pivot|trig\.sin|trig\.cos)\(([0-9]+)\)$)");
    for (const auto& in : b.inputs) {
      std::smatch m;
      if (!std::regex_match(in.source, m, source)) continue;
      std::size_t i = std::stoul(m[2]);
      const std::string kind = m[1];
      if (kind == "ur") i += ur_offset;
      if (kind == "trig.sin" || kind == "trig.cos") i = angles.at(i);
      const std::vector<int>& of = kind == "q" || kind == "dq" || kind == "trig.sin" || kind == "trig.cos"
                                       ? coordinate_agent
                                   : kind == "u" ? input_agent
                                                 : velocity_agent;
      if (i < of.size() && of[i] >= 0) out[in.symbol] = of[i];
    }
    return out;
  }

  // The body over the agents where that is proved, unrolled otherwise.
  std::string render(const FunctionBody& b) const {
    if (agents >= 2)
      if (auto looped = render_over_agents(b, agent_of(b), agents)) return *looped;
    return b.render();
  }
  // A body of ϕs, its gradient or its Hessian: over the graph's edges when that is proved,
  // else as render(b) (a potential of each robot alone runs over the agents).
  std::string render_potential(const FunctionBody& b, const ex& phi, const EdgeOutputs& out) const {
    if (agents >= 2)
      if (auto looped = render_over_edges(b, phi, out, agent_of(b), agents)) return *looped;
    return render(b);
  }
};

// `zero_first`: set the target to zero before writing its nonzero entries (a dense matrix or
// vector output).
// The target is zeroed first only when some entry is zero (every other one is assigned).
void assign_matrix(FunctionBody& body, const std::string& target, const matrix& m, bool zero_first = true) {
  bool some_zero = false;
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j) {
      if (m(i, j).is_zero()) {
        some_zero = true;
        continue;
      }
      const std::string index = m.cols() == 1 ? fmt::format("({})", i) : fmt::format("({}, {})", i, j);
      body.outputs.push_back({target + index, m(i, j)});
    }
  if (zero_first && some_zero) body.zero_first.push_back(target);
}

// The entries of m that are not identically zero (exact zero test), row-major: what a
// pcdgen::PatternMatrix stores.
using Pattern = std::vector<std::pair<unsigned, unsigned>>;
Pattern pattern_of(const matrix& m) {
  Pattern out;
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j)
      if (!is_zero_exactly(m(i, j))) out.emplace_back(i, j);
  return out;
}

// A PatternMatrix output: target.values[k] = m(pattern[k]), with `at` substituted when given.
// Every value is written, so the target needs no zeroing.
void assign_pattern(FunctionBody& body, const std::string& target, const matrix& m, const Pattern& pattern,
                    const GiNaC::exmap* at = nullptr) {
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    const ex e = m(pattern[k].first, pattern[k].second);
    body.outputs.push_back({fmt::format("{}.values[{}]", target, k), at ? e.subs(*at) : e});
  }
}

// The matrices the generated header stores by their patterns, by the name the header gives them.
struct StoredPatterns {
  std::vector<std::pair<std::string, const matrix*>> matrices;
  std::map<std::string, Pattern> of;
  StoredPatterns(const Model& model, const Decomposition& d, const ControlTerms& c)
      : matrices{{"As", &model.constraint_s},
                 {"Ds", &d.Ds},
                 {"beta", &d.beta},
                 {"S", &d.S},
                 {"Hs", &d.Hs},
                 {"Qs", &d.Qs},
                 {"Qsr", &d.Qsr},
                 {"Qrs", &d.Qrs},
                 {"Qr", &d.Qr},
                 {"Hr", &d.Hr},
                 {"B", &c.B},
                 {"hess_phi", &c.hess_phi},
                 {"StB", &c.StB}} {
    for (const auto& [name, m] : matrices) of[name] = pattern_of(*m);
  }
  const Pattern& operator[](const std::string& name) const { return of.at(name); }
  const matrix& matrix_named(const std::string& name) const {
    for (const auto& entry : matrices)
      if (entry.first == name) return *entry.second;
    throw std::logic_error("no stored matrix named " + name);
  }
};

FunctionBody body_with(const Names& names, bool velocities) {
  FunctionBody body;
  body.inputs = names.q_inputs;
  if (velocities) body.inputs.insert(body.inputs.end(), names.dq_inputs.begin(), names.dq_inputs.end());
  body.fixed_names = names.fixed;
  return body;
}

std::string doubles(const std::vector<double>& v) {
  std::vector<std::string> items;
  for (double x : v) items.push_back(cpp_double(x));
  return joined(items);
}

// A setting's value as C++; settings may be unlimited (runtime/pcdgen/settings.hpp).
std::string setting_value(double v) {
  if (std::isinf(v)) return v > 0 ? "pcdgen::unlimited" : "-pcdgen::unlimited";
  return cpp_double(v);
}

// The fields of a runtime settings struct as (C++ name, value), in the table's order, which is
// the struct's declaration order; `changed_only` leaves out the defaults.
using FieldValues = std::vector<std::pair<std::string, std::string>>;
template <class Settings, std::size_t N>
FieldValues field_values(const Settings& value, const std::array<NumberField<Settings>, N>& fields, bool changed_only) {
  const Settings defaults{};
  FieldValues out;
  for (const auto& f : fields)
    if (!changed_only || value.*f.member != defaults.*f.member)
      out.emplace_back(std::string(f.name), setting_value(value.*f.member));
  return out;
}

// As designated initializers: `{.name = value, ...}`, or `{}`.
std::string braced(const FieldValues& fields) {
  std::vector<std::string> items;
  for (const auto& [name, value] : fields) items.push_back("." + name + " = " + value);
  return items.empty() ? "{}" : "{" + joined(items) + "}";
}

// Gains::pbsc_thresholds, one field per line (a mustache list): the spec's fields, then the
// derived ones.
mstch::data threshold_fields(const SwitchingThresholds& t) {
  FieldValues fields = field_values(t, switching_fields, false);
  fields.emplace_back("eps_v_bound", setting_value(t.eps_v_bound));
  fields.emplace_back("separation", setting_value(t.separation));
  fields.emplace_back("settle", t.settle ? "true" : "false");
  mstch::data list{mstch::data::type::list};
  for (const auto& [field, value] : fields) {
    mstch::data item;
    item.set("field", field);
    item.set("value", value);
    list.push_back(item);
  }
  return list;
}

std::string actuator_value(const Actuator& a) {
  FieldValues fields = field_values(a, actuator_fields, true);
  if (a.delay != Actuator{}.delay) fields.emplace_back("delay", std::to_string(a.delay));
  return braced(fields);
}

std::string realism_value(const RealismSettings& r) {
  FieldValues fields = field_values(r, realism_fields, true);
  if (r.enabled) fields.emplace_back("enabled", "true");
  return braced(fields);
}

std::string quoted(const std::vector<NamedSymbol>& a, const std::vector<NamedSymbol>& b = {}) {
  std::vector<std::string> items;
  for (const auto& s : a) items.push_back("\"" + s.name + "\"");
  for (const auto& s : b) items.push_back("\"" + s.name + "\"");
  return joined(items);
}

}  // namespace

std::string comment_safe(const std::string& text) {
  std::string out;
  for (unsigned char c : text) out += (c >= 32 && c < 127 && c != '\\') ? static_cast<char>(c) : '?';
  return out;
}

namespace {

// The template's data and the keys it provides (render_template checks every tag against them).
struct HeaderData {
  mstch::data data;
  std::set<std::string> keys;
  void set(const std::string& key, const std::string& value) {
    data.set(key, value);
    keys.insert(key);
  }
  void set_list(const std::string& key, const mstch::data& list, std::initializer_list<std::string> item_keys) {
    data.set(key, list);
    keys.insert(key);
    keys.insert(item_keys);
  }
};

// The stamp and the sizes of the system.
void add_dimensions(HeaderData& h, const Model& model, const Decomposition& d, const ControlTerms& c,
                    const EmitOptions& options) {
  const unsigned nu = d.Ds.cols();
  h.set("version", PCDGEN_VERSION);
  h.set("spec_file", comment_safe(options.spec_file));
  h.set("spec_hash", options.spec_hash);
  h.set("system", model.system);  // the spec's name, for comments and Model::name
  h.set("namespace", system_namespace(model.system));
  h.set("runtime_version", std::to_string(kRuntimeVersion));
  h.set("n", std::to_string(model.n()));
  h.set("ns", std::to_string(model.ns()));
  h.set("nr", std::to_string(model.nr()));
  h.set("p", std::to_string(model.p()));
  h.set("nu", std::to_string(nu));
  h.set("nv", std::to_string(nu + model.nr()));
  h.set("ni", std::to_string(model.inputs.size()));
  h.set("switching_count", std::to_string(c.switching.size()));
  h.set("beta_zero", d.beta_zero() ? "true" : "false");
}

bool diagonal(const matrix& m) {
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j)
      if (i != j && !is_zero_exactly(m(i, j))) return false;
  return true;
}

// What the generator proved about the matrices' structure (exact zero tests): the patterns the
// header stores its matrices by, and diagonal Hs, Hr.
void add_structure(HeaderData& h, const Decomposition& d, const StoredPatterns& patterns) {
  mstch::data list{mstch::data::type::list};
  for (const auto& [name, m] : patterns.matrices) {
    std::vector<std::string> entries;
    for (const auto& [i, j] : patterns[name]) entries.push_back(fmt::format("{{{}, {}}}", i, j));
    mstch::data item;
    item.set("name", name);
    item.set("nnz", std::to_string(entries.size()));
    item.set("entries", joined(entries));
    list.push_back(item);
  }
  h.set_list("patterns", list, {"name", "nnz", "entries"});
  h.set("Hs_diagonal", diagonal(d.Hs) ? "true" : "false");
  h.set("Hr_diagonal", diagonal(d.Hr) ? "true" : "false");
}

// The spec's names as strings (for logs and lookups by name) and the angle flags of r.
void add_names(HeaderData& h, const Model& model) {
  h.set("coordinate_names", quoted(model.s, model.r));
  h.set("velocity_names", quoted(model.ds, model.dr));
  h.set("input_names", quoted(model.inputs));
  std::vector<std::string> angles;
  for (bool a : model.r_is_angle) angles.push_back(a ? "true" : "false");
  h.set("r_is_angle", joined(angles));
  std::vector<std::string> free;
  for (unsigned i = 0; i < model.nr(); ++i)
    free.push_back(i < model.control.r_free.size() && model.control.r_free[i] ? "true" : "false");
  h.set("r_free", joined(free));
  std::vector<std::string> lower, upper;
  for (unsigned i = 0; i < model.nr(); ++i) {
    const bool given = model.r_bounded[i];
    lower.push_back(given ? cpp_double(model.r_bounds[i].first) : "-pcdgen::unlimited");
    upper.push_back(given ? cpp_double(model.r_bounds[i].second) : "pcdgen::unlimited");
  }
  h.set("r_lower", joined(lower));
  h.set("r_upper", joined(upper));
}

// Params and Gains: their fields, names and the by-index accessors' cases (mustache lists), the
// diagonal gains, and the gains one controller sets for itself (controller 0: PBVC, 1: PBSC).
void add_parameters_and_gains(HeaderData& h, const Model& model, const ControlTerms& c) {
  // Params' fields: a shared parameter is a double, a per-agent one an array over the agents (its
  // field declared where its first agent's copy comes).
  mstch::data parameters{mstch::data::type::list}, fields{mstch::data::type::list};
  std::vector<std::string> parameter_names, parameter_spread;
  std::map<std::string, std::vector<std::string>> agent_values;
  for (const auto& p : model.parameters)
    if (p.agent > 0) agent_values[template_parameter_name(p)].push_back(cpp_double(p.value));
  for (const auto& p : model.parameters) {
    mstch::data item;
    item.set("access", parameter_access(p));
    item.set("index", std::to_string(parameter_names.size()));
    parameters.push_back(item);
    parameter_names.push_back("\"" + p.name.name + "\"");
    parameter_spread.push_back(p.spread ? "true" : "false");
    if (p.agent > 1) continue;
    const std::string name = p.agent ? template_parameter_name(p) : p.name.name;
    std::string comment = name;
    if (!p.unit.empty()) comment += " [" + p.unit + "]";
    if (!p.description.empty()) comment += " " + p.description;
    if (p.agent) comment += fmt::format(", agent k's {}k at [k - 1]", name);
    mstch::data field;
    field.set("type", p.agent ? fmt::format("std::array<double, {}>", model.agent_count) : "double");
    field.set("field", parameter_field(name));
    field.set("value", p.agent ? "{" + joined(agent_values.at(name)) + "}" : cpp_double(p.value));
    field.set("comment", comment_safe(comment));
    fields.push_back(field);
  }
  h.set_list("parameters", parameters, {"access", "index"});
  h.set_list("parameter_fields", fields, {"type", "field", "value", "comment"});
  mstch::data gains{mstch::data::type::list};
  std::vector<std::string> gain_names;
  for (const auto& g : model.control.gains) {
    if (is_list_gain(g.name.name)) continue;
    mstch::data item;
    item.set("field", gain_field(g.name.name));
    item.set("name", g.name.name);
    item.set("value", cpp_double(g.value));
    item.set("index", std::to_string(gain_names.size()));
    gains.push_back(item);
    gain_names.push_back("\"" + g.name.name + "\"");
  }
  h.set_list("gains", gains, {"field", "name", "value", "index"});
  h.set("parameter_count", std::to_string(parameter_names.size()));
  h.set("parameter_names", joined(parameter_names));
  h.set("parameter_spread", joined(parameter_spread));
  h.set("gain_count", std::to_string(gain_names.size()));
  h.set("gain_names", joined(gain_names));
  h.set("bs", doubles(c.bs));
  h.set("kp", doubles(c.kp));
  h.set("kd", doubles(c.kd));
  mstch::data overrides{mstch::data::type::list};
  auto add_overrides = [&](const std::vector<std::pair<std::string, double>>& given, const char* controller) {
    for (const auto& [name, value] : given) {
      mstch::data item;
      item.set("controller", controller);
      item.set("field", gain_field(name));
      item.set("value", cpp_double(value));
      overrides.push_back(item);
    }
  };
  add_overrides(model.control.pbvc_gains, "0");
  add_overrides(model.control.pbsc_gains, "1");
  h.set_list("controller_gain_overrides", overrides, {"controller", "field", "value"});
}

// The runtime's settings structs as values (runtime/pcdgen/settings.hpp): the stop criteria,
// Theorem 3's thresholds with where they came from, the actuators (only what differs from an
// ideal one), the simulation block and realism.
void add_settings(HeaderData& h, const Model& model, const ControlTerms& c) {
  h.set("pbvc_stop", braced(field_values(c.pbvc_stop.value, stop_fields, false)));
  h.set("pbsc_stop", braced(field_values(c.pbsc_stop.value, stop_fields, false)));
  h.set_list("pbsc_thresholds", threshold_fields(generated_thresholds(c)), {"field", "value"});
  h.set("pbsc_thresholds_note", !c.thresholds ? std::string("no switching set of two or more configurations")
                                : c.thresholds->available
                                    ? fmt::format("D: {}; δm: {}; εv: {}", c.thresholds->D_source,
                                                  c.thresholds->delta_m_source, c.thresholds->eps_v_source)
                                    : c.thresholds->reason);
  std::vector<std::string> actuators;
  for (const ActuatorSetup& a : model.actuators) actuators.push_back(actuator_value(a.actuator));
  h.set("actuators", joined(actuators));
  h.set("t_final", cpp_double(model.simulation.t_final));
  h.set("dt", cpp_double(model.simulation.dt));
  h.set("control_rate", cpp_double(model.simulation.control_rate));
  h.set("realism", realism_value(model.simulation.realism));
}

// A body evaluated at a state (q, v): v bound to the locals v0, v1, ..., q̇ = S v (eq. 6), and the
// substitution of that q̇ for the velocity symbols, so the dynamic terms are written at it.
struct StateBody {
  FunctionBody b;
  std::vector<GiNaC::symbol> v;
  matrix dq;
  GiNaC::exmap at_dq;
};

StateBody state_body(const Names& names, const Model& model, const Decomposition& d, const StoredPatterns& patterns) {
  StateBody s{body_with(names, false), {}, matrix(model.n(), 1), {}};
  for (unsigned j = 0; j < d.S.cols(); ++j) {
    s.v.emplace_back(admissible_velocity_local(j));
    s.b.inputs.push_back({s.v.back(), admissible_velocity_local(j), fmt::format("v({})", j)});
  }
  for (const auto& [i, j] : patterns["S"]) s.dq(i, 0) += d.S(i, j) * s.v[j];
  for (unsigned i = 0; i < model.n(); ++i) {
    const NamedSymbol& velocity = i < model.ns() ? model.ds[i] : model.dr[i - model.ns()];
    s.at_dq[velocity.symbol] = s.dq(i, 0);
  }
  return s;
}

// Sᵀ(τ0 − ∂V/∂q): the known part of the projected forces of eq. (12).
matrix projected_known_forces(const Decomposition& d, const ControlTerms& c, const StoredPatterns& patterns) {
  matrix f0(d.S.cols(), 1);
  for (const auto& [i, j] : patterns["S"]) f0(j, 0) += d.S(i, j) * (c.tau0(i, 0) - c.grad_V(i, 0));
  return f0;
}

// The projected forces Sᵀτ = (SᵀB) u + Sᵀ(τ0 − ∂V/∂q) of eq. (12) for the inputs u, bound in b as
// u0, u1, ...: one expression per admissible velocity.
matrix projected_forces(FunctionBody& b, const Decomposition& d, const ControlTerms& c,
                        const StoredPatterns& patterns) {
  std::vector<GiNaC::symbol> u;
  for (unsigned k = 0; k < c.StB.cols(); ++k) {
    u.emplace_back(input_local(k));
    b.inputs.push_back({u.back(), input_local(k), fmt::format("u({})", k)});
  }
  matrix f = projected_known_forces(d, c, patterns);
  for (const auto& [j, k] : patterns["StB"]) f(j, 0) += c.StB(j, k) * u[k];
  // u0/rw + u1/rw → (u0 + u1)/rw: one division per force, not one per input.
  for (unsigned j = 0; j < f.rows(); ++j) f(j, 0) = GiNaC::collect_common_factors(f(j, 0));
  return f;
}

constexpr std::array<const char*, 6> dynamic_term_names{"Hs", "Qs", "Hr", "Qr", "Qsr", "Qrs"};

// Everything the control step needs at one state (q, v) as one body, so that the common
// subexpressions of all of it, above all each angle's sin and cos, are evaluated once:
// Kinematics, q̇ = S v (eq. 6), the DynamicTerms at that q̇ (q̇ substituted symbolically), B, τ0,
// ∂V/∂q, SᵀB and Sᵀ(τ0 − ∂V/∂q).
std::string state_terms_body(const Names& names, const Model& model, const Decomposition& d, const ControlTerms& c,
                             const StoredPatterns& patterns) {
  StateBody s = state_body(names, model, d, patterns);
  // A stored matrix by its pattern; the dynamic terms with q̇ = S v substituted.
  const auto stored = [&](const std::string& target, const std::string& name, bool at_S_v = false) {
    assign_pattern(s.b, target, patterns.matrix_named(name), patterns[name], at_S_v ? &s.at_dq : nullptr);
  };
  stored("k.Ds", "Ds");
  stored("k.beta", "beta");
  stored("k.S", "S");
  assign_matrix(s.b, "dq", s.dq);
  for (const char* term : dynamic_term_names) stored(std::string("d.") + term, term, true);
  stored("B", "B");
  assign_matrix(s.b, "tau0", c.tau0);
  assign_matrix(s.b, "dV", c.grad_V);
  // The projected forces of eq. (12), Sᵀτ = (SᵀB) u + Sᵀ(τ0 − ∂V/∂q): what eqs. (9)-(10) and the
  // allocation use, without forming τ in R^n.
  stored("StB", "StB");
  assign_matrix(s.b, "f0", projected_known_forces(d, c, patterns));
  names.use_given_trig(s.b);
  return names.render(s.b);
}

// What one RK4 stage needs at (q, v) under inputs u held over the step: q̇ = S v, the DynamicTerms
// at it and the projected forces Sᵀτ = (SᵀB) u + Sᵀ(τ0 − ∂V/∂q) of eq. (12) as one expression per
// admissible velocity. Neither the kinematics nor SᵀB are stored: no stage reads them.
std::string stage_terms_body(const Names& names, const Model& model, const Decomposition& d, const ControlTerms& c,
                             const StoredPatterns& patterns) {
  StateBody s = state_body(names, model, d, patterns);
  assign_matrix(s.b, "dq", s.dq);
  for (const char* term : dynamic_term_names)
    assign_pattern(s.b, std::string("d.") + term, patterns.matrix_named(term), patterns[term], &s.at_dq);
  assign_matrix(s.b, "f", projected_forces(s.b, d, c, patterns));
  names.use_given_trig(s.b);
  return names.render(s.b);
}

// The pivot H_ii of diag(Hs, Hr), i < nu for Hs.
ex diagonal_pivot(const Decomposition& d, unsigned i) {
  const unsigned nu = d.Hs.rows();
  return i < nu ? d.Hs(i, i) : d.Hr(i - nu, i - nu);
}

// Whether e depends on the parameters alone: no coordinate, velocity or time in it. A formation's
// m and Ic + m d² are; the pivots of a robot whose inertia varies with r are not.
bool of_parameters_alone(const ex& e, const Model& model) {
  for (const auto* symbols : {&model.s, &model.r, &model.ds, &model.dr})
    for (const NamedSymbol& x : *symbols)
      if (e.has(x.symbol)) return false;
  return !e.has(model.time);
}

// Hs, Hr diagonal (known at generation) and the body has v̇ itself: with q̇ = S v substituted,
// v̇_i = (Sᵀτ − Q v)_i / H_ii, eqs. (9)-(10), the pivots H_ii out for the runtime's singularity
// test. `projected`: Sᵀτ = [us; ur] as given (eq. 12 driven directly), otherwise the forces of the
// inputs u and the known ones, Sᵀ(B u + τ0 − ∂V/∂q). One pass, nothing stored between the dynamic
// terms and the accelerations: what the hand-written form does. A pivot of the parameters alone
// is neither computed nor divided by here: v̇_i = (Sᵀτ − Q v)_i · c.inverse_pivot(i), which
// parameter_terms() computes, and tests, once for each P (parameter_terms_body).
std::string diagonal_dynamics_body(const Names& names, const Model& model, const Decomposition& d,
                                   const ControlTerms& c, const StoredPatterns& patterns, bool projected) {
  StateBody s = state_body(names, model, d, patterns);
  assign_matrix(s.b, "dq", s.dq);
  const unsigned nu = d.Hs.rows(), nv = d.S.cols();
  matrix Qv(nv, 1);  // [Qs Qsr; Qrs Qr] v by the blocks' patterns
  const auto add_block = [&](const char* name, unsigned row0, unsigned col0) {
    const matrix& Q = patterns.matrix_named(name);
    for (const auto& [i, j] : patterns[name]) Qv(row0 + i, 0) += Q(i, j) * s.v[col0 + j];
  };
  add_block("Qs", 0, 0);
  add_block("Qsr", 0, nu);
  add_block("Qrs", nu, 0);
  add_block("Qr", nu, nu);
  matrix f(nv, 1);
  if (projected) {
    for (unsigned i = 0; i < nv; ++i) {
      const GiNaC::symbol g(projected_force_local(i));
      s.b.inputs.push_back(
          {g, projected_force_local(i), i < nu ? fmt::format("us({})", i) : fmt::format("ur({})", i - nu)});
      f(i, 0) = g;
    }
  } else {
    f = projected_forces(s.b, d, c, patterns);
  }
  matrix spivot(nu, 1), rpivot(nv - nu, 1), dv(nv, 1);
  for (unsigned i = 0; i < nv; ++i) {
    const ex pivot = diagonal_pivot(d, i);
    const ex force = f(i, 0) - Qv(i, 0).subs(s.at_dq);
    if (of_parameters_alone(pivot, model)) {
      const GiNaC::symbol h(inverse_pivot_local(i));
      s.b.inputs.push_back({h, inverse_pivot_local(i), fmt::format("c.inverse_pivot({})", i)});
      dv(i, 0) = force * h;
      continue;
    }
    (i < nu ? spivot(i, 0) : rpivot(i - nu, 0)) = pivot;
    dv(i, 0) = force / pivot;
  }
  assign_matrix(s.b, "spivot", spivot, false);
  assign_matrix(s.b, "rpivot", rpivot, false);
  assign_matrix(s.b, "dv", dv);
  // The status checks as each value is written: no pass over the outputs afterwards.
  s.b.observers = {{"dq", "check.dq"}, {"dv", "check.dv"}, {"spivot", "check.pivot_s"}, {"rpivot", "check.pivot_r"}};
  s.b.observed_only = {"spivot", "rpivot"};  // the pivots go to the checks, not to a local
  names.use_given_trig(s.b);
  return names.render(s.b);
}

// ParameterTerms of the diagonal body above: 1/H_ii for each pivot of the parameters alone (zero
// for the others, which diagonal_dynamics() divides by itself), with those pivots' singularity
// checks, made once for each P instead of at every evaluation. Empty when no body uses them.
std::string parameter_terms_body(const Names& names, const Model& model, const Decomposition& d, bool fused) {
  FunctionBody b = body_with(names, false);
  const unsigned nu = d.Hs.rows(), nv = d.S.cols();
  matrix inverse(nv, 1), spivot(nu, 1), rpivot(nv - nu, 1);
  for (unsigned i = 0; fused && i < nv; ++i) {
    const ex pivot = diagonal_pivot(d, i);
    if (!of_parameters_alone(pivot, model)) continue;
    (i < nu ? spivot(i, 0) : rpivot(i - nu, 0)) = pivot;
    inverse(i, 0) = 1 / pivot;
  }
  assign_matrix(b, "c.inverse_pivot", inverse);
  assign_matrix(b, "spivot", spivot, false);
  assign_matrix(b, "rpivot", rpivot, false);
  b.observers = {{"spivot", "check.pivot_s"}, {"rpivot", "check.pivot_r"}};
  b.observed_only = {"spivot", "rpivot"};
  return names.render(b);
}

// How many pivots of the diagonal body are of the parameters alone (inverted by parameter_terms()).
unsigned constant_pivot_count(const Model& model, const Decomposition& d, bool fused) {
  unsigned count = 0;
  for (unsigned i = 0; fused && i < d.S.cols(); ++i) count += of_parameters_alone(diagonal_pivot(d, i), model);
  return count;
}

// A note for a C++ string literal: printable ASCII without backslash or double quote.
std::string literal_safe(const std::string& text) {
  std::string out = comment_safe(text);
  for (char& ch : out)
    if (ch == '"') ch = '\'';
  return out;
}

// Sec. IV-D: the uncertain parameters, their bounds and, where the structure is proved, ∂Qsr/∂θk
// at q̇ = S v (a list of zero or one body).
void add_uncertainty(HeaderData& h, const Names& names, const Model& model, const Decomposition& d,
                     const ControlTerms& c, const StoredPatterns& patterns) {
  const UncertaintyStructure& u = c.uncertainty;
  std::vector<std::string> indices, lower, upper;
  for (unsigned k : u.parameters) {
    indices.push_back(std::to_string(k));
    lower.push_back(cpp_double(model.parameters[k].lower));
    upper.push_back(cpp_double(model.parameters[k].upper));
  }
  h.set("uncertain_count", std::to_string(u.parameters.size()));
  h.set("uncertain_parameters", joined(indices));
  h.set("uncertain_lower", joined(lower));
  h.set("uncertain_upper", joined(upper));
  h.set("uncertainty_available", u.available() ? "true" : "false");
  h.set("uncertainty_note",
        literal_safe(u.parameters.empty() ? u.reason : std::string(truth_text(u.verdict)) + ": " + u.reason));
  mstch::data bodies{mstch::data::type::list};
  if (u.available()) {
    StateBody s = state_body(names, model, d, patterns);
    for (std::size_t k = 0; k < u.dQsr.size(); ++k) {
      matrix at(u.dQsr[k].rows(), u.dQsr[k].cols());
      for (unsigned i = 0; i < at.rows(); ++i)
        for (unsigned j = 0; j < at.cols(); ++j) at(i, j) = u.dQsr[k](i, j).subs(s.at_dq);
      assign_matrix(s.b, fmt::format("dQ[{}]", k), at);
    }
    mstch::data item;
    item.set("body", names.render(s.b));
    bodies.push_back(item);
  }
  h.set_list("qsr_parameter_derivatives", bodies, {"body"});
}

// The traction block's contacts (a list of zero or one item): the header carries the function
// only for a spec that has the block.
void add_traction(HeaderData& h, const Names& names, const Model& model, const Decomposition& d, const ControlTerms& c,
                  const StoredPatterns& patterns) {
  mstch::data list{mstch::data::type::list};
  const auto& contacts = model.traction.contacts;
  if (!contacts.empty()) {
    StateBody s = state_body(names, model, d, patterns);
    std::vector<GiNaC::symbol> dv;
    for (unsigned j = 0; j < d.S.cols(); ++j) {
      dv.emplace_back(acceleration_local(j));
      s.b.inputs.push_back({dv.back(), acceleration_local(j), fmt::format("dv({})", j)});
    }
    for (unsigned k = 0; k < model.inputs.size(); ++k)
      s.b.inputs.push_back({model.inputs[k].symbol, input_local(k), fmt::format("u({})", k)});
    const TractionTerms t = traction_terms(model, d, c, s.v, dv, s.at_dq, s.dq);
    assign_matrix(s.b, "force2", t.force2);
    assign_matrix(s.b, "normal", t.normal);
    std::vector<std::string> labels, mu;
    for (const Contact& k : contacts) {
      labels.push_back("\"" + k.name + "\"");
      mu.push_back(cpp_double(k.mu));
    }
    mstch::data item;
    item.set("contact_count", std::to_string(contacts.size()));
    item.set("contact_names", joined(labels));
    item.set("contact_mu", joined(mu));
    item.set("body", names.render(s.b));
    list.push_back(item);
  }
  h.set_list("traction", list, {"contact_count", "contact_names", "contact_mu", "body"});
}

// One function body per emitted function: its outputs (target, matrix), CSE'd together.
void add_function_bodies(HeaderData& h, const Names& names, const Model& model, const Decomposition& d,
                         const ControlTerms& c, const StoredPatterns& patterns, const EmitOptions& options) {
  using Outputs = std::vector<std::pair<std::string, const matrix*>>;
  auto emit_body = [&](const std::string& key, bool velocities, const Outputs& outputs) {
    FunctionBody b = body_with(names, velocities);
    for (const auto& [target, m] : outputs) assign_matrix(b, target, *m);
    h.set(key, names.render(b));
  };
  // Outputs (target, stored matrix name) written by their patterns, then dense outputs.
  using PatternOutputs = std::vector<std::pair<std::string, std::string>>;
  auto emit_pattern_body = [&](const std::string& key, bool velocities, const PatternOutputs& stored,
                               const Outputs& dense = {}) {
    FunctionBody b = body_with(names, velocities);
    for (const auto& [target, name] : stored) assign_pattern(b, target, patterns.matrix_named(name), patterns[name]);
    for (const auto& [target, m] : dense) assign_matrix(b, target, *m);
    h.set(key, names.render(b));
  };
  emit_body("inertia_body", false, {{"M", &model.M}});
  emit_body("coriolis_body", true, {{"C", &d.C}});
  emit_pattern_body("constraint_body", false, {{"A_s", "As"}});
  emit_pattern_body("kinematics_body", false, {{"k.Ds", "Ds"}, {"k.beta", "beta"}, {"k.S", "S"}});
  emit_pattern_body(
      "dynamic_terms_body", true,
      {{"d.Hs", "Hs"}, {"d.Qs", "Qs"}, {"d.Hr", "Hr"}, {"d.Qr", "Qr"}, {"d.Qsr", "Qsr"}, {"d.Qrs", "Qrs"}});
  emit_pattern_body("actuation_body", false, {{"B", "B"}}, {{"tau0", &c.tau0}});
  std::vector<std::string> angles;
  for (unsigned i : names.angles) angles.push_back(std::to_string(i));
  h.set("angle_count", std::to_string(angles.size()));
  h.set("angles", joined(angles));
  h.set("state_terms_body", state_terms_body(names, model, d, c, patterns));
  // Emitted when Hs and Hr are diagonal with no structurally zero pivot (the runtime's solve_spd
  // reports that one singular).
  bool zero_pivot = false;
  for (unsigned i = 0; i < d.Hs.rows(); ++i) zero_pivot = zero_pivot || is_zero_exactly(d.Hs(i, i));
  for (unsigned i = 0; i < d.Hr.rows(); ++i) zero_pivot = zero_pivot || is_zero_exactly(d.Hr(i, i));
  const bool fused = diagonal(d.Hs) && diagonal(d.Hr) && !zero_pivot && !options.choices.solved_dynamics;
  h.set("diagonal_inertia", fused ? "true" : "false");
  // One of the two stage bodies (a list of zero or one item each): the header carries no body the
  // runtime does not call.
  mstch::data diagonal_dynamics{mstch::data::type::list}, stage_terms{mstch::data::type::list};
  mstch::data item;
  if (fused) {
    item.set("body", diagonal_dynamics_body(names, model, d, c, patterns, false));
    item.set("projected_body", diagonal_dynamics_body(names, model, d, c, patterns, true));
    diagonal_dynamics.push_back(item);
  } else {
    item.set("body", stage_terms_body(names, model, d, c, patterns));
    stage_terms.push_back(item);
  }
  h.set_list("diagonal_dynamics", diagonal_dynamics, {"body", "projected_body"});
  h.set("parameter_terms_body", parameter_terms_body(names, model, d, fused));
  const unsigned constant_pivots = constant_pivot_count(model, d, fused);
  h.set("uses_parameter_terms", constant_pivots > 0 ? "true" : "false");
  h.set("constant_pivots", fused && constant_pivots == d.S.cols() ? "true" : "false");
  h.set_list("stage_terms", stage_terms, {"body"});
  emit_body("potential_gradient_body", false, {{"dV", &c.grad_V}});
  {
    AllocationBlocks blocks = allocation_blocks(c.StB);
    if (options.choices.factorised_allocation) blocks.solvable = false;
    FunctionBody b = body_with(names, false);
    if (blocks.solvable) {
      add_allocation_outputs(b, c.StB, blocks);
      // An input no block solves for (a column of SᵀB that is zero) stays zero.
      const auto solved = std::count_if(b.outputs.begin(), b.outputs.end(),
                                        [](const OutputAssignment& o) { return o.target.rfind("u(", 0) == 0; });
      if (solved < static_cast<long>(c.StB.cols())) b.zero_first.push_back("u");
    } else {
      b.zero_first = {"u", "det", "bound"};  // the runtime factorises SᵀB instead
    }
    h.set("allocation_by_blocks", blocks.solvable ? "true" : "false");
    h.set("allocation_block_count", std::to_string(blocks.solvable ? blocks.rows.size() : 1));
    h.set("allocation_body", names.render(b));
  }
  {
    // ϕs, ∂ϕs/∂s and ∂²ϕs/∂s²: a formation's over its graph's edges (emit/edge_loop.hpp).
    EdgeOutputs value, gradient, derivatives;
    value.value = true;
    for (const auto& s_i : model.s) gradient.s.push_back(s_i.symbol);
    gradient.gradient = &c.grad_phi;
    derivatives = gradient;
    derivatives.hessian = &c.hess_phi;
    derivatives.hessian_pattern = &patterns["hess_phi"];
    FunctionBody b = body_with(names, false);
    b.outputs.push_back({"return", c.phi_s});
    h.set("phi_s_body", names.render_potential(b, c.phi_s, value));
    b = body_with(names, false);
    assign_matrix(b, "grad", c.grad_phi);
    h.set("phi_s_gradient_body", names.render_potential(b, c.phi_s, gradient));
    b = body_with(names, false);
    assign_pattern(b, "hess", c.hess_phi, patterns["hess_phi"]);
    assign_matrix(b, "grad", c.grad_phi);
    h.set("phi_s_derivatives_body", names.render_potential(b, c.phi_s, derivatives));
  }
  emit_body("profile_body", false, {{"ro", &c.ro}, {"dro", &c.dro}, {"ddro", &c.ddro}});
  emit_body("targets_body", false, {{"pbvc", &c.target_pbvc}, {"pbsc", &c.target_pbsc}});
  const unsigned n = model.n();
  matrix q0(n, 1), dq0(n, 1);
  for (unsigned i = 0; i < n; ++i) q0(i, 0) = model.simulation.q0[i], dq0(i, 0) = model.simulation.dq0[i];
  emit_body("initial_state_body", false, {{"q0", &q0}, {"dq0", &dq0}});
  // One case per switching configuration r_σ.
  mstch::data cases{mstch::data::type::list};
  for (std::size_t k = 0; k < c.switching.size(); ++k) {
    FunctionBody b = body_with(names, false);
    b.indent = "        ";
    for (unsigned i = 0; i < model.nr(); ++i)
      if (!c.switching[k](i, 0).is_zero()) b.outputs.push_back({fmt::format("r({})", i), c.switching[k](i, 0)});
    mstch::data item;
    item.set("index", std::to_string(k));
    item.set("body", b.render());
    cases.push_back(item);
  }
  h.set_list("switching_cases", cases, {"index", "body"});
}

}  // namespace

EmittedFiles emit_system(const Model& model, const Decomposition& d, const ControlTerms& c,
                         const EmitOptions& options) {
  HeaderData h;
  add_dimensions(h, model, d, c, options);
  const StoredPatterns patterns(model, d, c);
  add_structure(h, d, patterns);
  add_names(h, model);
  add_parameters_and_gains(h, model, c);
  add_settings(h, model, c);
  const Names names(model, d, c, options.choices);
  add_function_bodies(h, names, model, d, c, patterns, options);
  add_uncertainty(h, names, model, d, c, patterns);
  add_traction(h, names, model, d, c, patterns);
  EmittedFiles files;
  files[model.system + "/" + model.system + ".hpp"] = render_template("system.hpp.mustache", h.data, h.keys);
  return files;
}

}  // namespace pcdgen
