#include "emit/header_view.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <tuple>

#include "emit/mangle.hpp"
#include "emit/obstacle_tables.hpp"
#include "io/text.hpp"

namespace pcdgen {
namespace {

using GiNaC::matrix;
namespace mstch = kainjow::mustache;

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

void HeaderData::set(const std::string& key, const std::string& value) {
  data.set(key, value);
  keys.insert(key);
}

void HeaderData::set_list(const std::string& key, const kainjow::mustache::data& list,
                          std::initializer_list<std::string> item_keys) {
  data.set(key, list);
  keys.insert(key);
  keys.insert(item_keys);
}

namespace {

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
  h.set("Hs_diagonal", is_diagonal(d.Hs) ? "true" : "false");
  h.set("Hr_diagonal", is_diagonal(d.Hr) ? "true" : "false");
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
    item.set("access", parameter_entry(p).text());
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
  auto add = [&](const char* controller, const std::string& field, double value) {
    mstch::data item;
    item.set("controller", controller);
    item.set("field", field);
    item.set("value", cpp_double(value));
    overrides.push_back(item);
  };
  // Scalar gains by their field; bs, kp, kd (their scalar symbols are entry 0 of the arrays) entry
  // by entry, every entry where the controller's own differ from control.gains'.
  auto add_overrides = [&](const std::vector<std::pair<std::string, double>>& given, const DiagonalGains& own,
                           const char* controller) {
    for (const auto& [name, value] : given)
      if (!is_list_gain(name)) add(controller, gain_field(name), value);
    for (const auto& [name, entries, shared] :
         {std::tuple{"bs", &own.bs, &c.bs}, {"kp", &own.kp, &c.kp}, {"kd", &own.kd, &c.kd}})
      if (*entries != *shared)
        for (std::size_t i = 0; i < entries->size(); ++i)
          add(controller, fmt::format("{}[{}]", name, i), (*entries)[i]);
  };
  add_overrides(model.control.pbvc.gains, c.pbvc_gains, "0");
  add_overrides(model.control.pbsc.gains, c.pbsc_gains, "1");
  h.set_list("controller_gain_overrides", overrides, {"controller", "field", "value"});
}

// The runtime's settings structs as values (runtime/pcdgen/settings.hpp): the stop criteria,
// Theorem 3's thresholds with where they came from, the actuators (only what differs from an
// ideal one), the simulation block and realism.
void add_settings(HeaderData& h, const Model& model, const ControllerPlan& plan) {
  const ControlTerms& c = plan.terms();
  const ThresholdDerivation& t = plan.thresholds();
  h.set("pbvc_stop", braced(field_values(c.pbvc_stop.value, stop_fields, false)));
  h.set("pbsc_stop", braced(field_values(c.pbsc_stop.value, stop_fields, false)));
  h.set_list("pbsc_thresholds", threshold_fields(plan.generated_thresholds()), {"field", "value"});
  h.set("pbsc_thresholds_note",
        t.available ? fmt::format("D: {}; δm: {}; εv: {}", t.D_source, t.delta_m_source, t.eps_v_source) : t.reason);
  std::vector<std::string> actuators;
  for (const ActuatorSetup& a : model.actuators) actuators.push_back(actuator_value(a.actuator));
  h.set("actuators", joined(actuators));
  h.set("t_final", cpp_double(model.simulation.t_final));
  h.set("dt", cpp_double(model.simulation.dt));
  h.set("control_rate", cpp_double(model.simulation.control_rate));
  h.set("realism", realism_value(model.simulation.realism));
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
void add_uncertainty(HeaderData& h, const SystemNames& names, const Model& model, const UncertaintyStructure& u,
                     const SystemBodies& bodies) {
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
  mstch::data list{mstch::data::type::list};
  if (bodies.qsr_parameter_derivatives) {
    mstch::data item;
    item.set("body", names.render(*bodies.qsr_parameter_derivatives));
    list.push_back(item);
  }
  h.set_list("qsr_parameter_derivatives", list, {"body"});
}

// The traction block's contacts (a list of zero or one item): the header carries the function
// only for a spec that has the block.
void add_traction(HeaderData& h, const SystemNames& names, const Model& model, const SystemBodies& bodies) {
  mstch::data list{mstch::data::type::list};
  if (bodies.traction) {
    std::vector<std::string> labels, mu;
    for (const Contact& k : model.traction.contacts) {
      labels.push_back("\"" + k.name + "\"");
      mu.push_back(cpp_double(k.mu));
    }
    mstch::data item;
    item.set("contact_count", std::to_string(model.traction.contacts.size()));
    item.set("contact_names", joined(labels));
    item.set("contact_mu", joined(mu));
    item.set("force2_body", names.render(bodies.traction->force2));
    item.set("normal_body", names.render(bodies.traction->normal));
    item.set("normal_fixed", bodies.traction->normal_fixed ? std::string("true") : std::string("false"));
    item.set("command_margin", cpp_double(model.traction.command_margin));
    list.push_back(item);
  }
  h.set_list(
      "traction", list,
      {"contact_count", "contact_names", "contact_mu", "force2_body", "normal_body", "normal_fixed", "command_margin"});
}

// The spec's obstacles as the Model's clearance tables (a list of zero or one item): a system
// without obstacles gets none, and its header is unchanged.
void add_obstacles(HeaderData& h, const Model& model) {
  mstch::data list{mstch::data::type::list};
  if (model.control.obstacles) list.push_back(obstacle_tables(*model.control.obstacles));
  h.data.set("obstacles", list);
  h.keys.insert("obstacles");
  h.keys.insert(obstacle_table_tags().begin(), obstacle_table_tags().end());
}

// Every function body as text: over the agents or the edges where that is proved.
void add_function_bodies(HeaderData& h, const SystemNames& names, const Decomposition& d, const SystemBodies& b) {
  h.set("inertia_body", names.render(b.inertia));
  h.set("coriolis_body", names.render(b.coriolis));
  h.set("constraint_body", names.render(b.constraint));
  h.set("kinematics_body", names.render(b.kinematics));
  h.set("dynamic_terms_body", names.render(b.dynamic_terms));
  h.set("actuation_body", names.render(b.actuation));
  std::vector<std::string> angles;
  for (unsigned i : names.angles) angles.push_back(std::to_string(i));
  h.set("angle_count", std::to_string(angles.size()));
  h.set("angles", joined(angles));
  h.set("state_terms_body", names.render(b.state_terms));
  h.set("diagonal_inertia", b.diagonal_inertia ? "true" : "false");
  // One of the two stage bodies (a list of zero or one item each): the header carries no body the
  // runtime does not call.
  mstch::data diagonal_dynamics{mstch::data::type::list}, stage_terms{mstch::data::type::list};
  mstch::data item;
  if (b.diagonal_dynamics) {
    item.set("body", names.render(*b.diagonal_dynamics));
    item.set("projected_body", names.render(*b.projected_diagonal_dynamics));
    diagonal_dynamics.push_back(item);
  } else {
    item.set("body", names.render(*b.stage_terms));
    stage_terms.push_back(item);
  }
  h.set_list("diagonal_dynamics", diagonal_dynamics, {"body", "projected_body"});
  h.set("parameter_terms_body", names.render(b.parameter_terms));
  h.set("uses_parameter_terms", b.constant_pivots > 0 ? "true" : "false");
  h.set("constant_pivots", b.diagonal_inertia && b.constant_pivots == d.S.cols() ? "true" : "false");
  h.set_list("stage_terms", stage_terms, {"body"});
  h.set("potential_gradient_body", names.render(b.potential_gradient));
  h.set("allocation_by_blocks", b.allocation_by_blocks ? "true" : "false");
  h.set("allocation_block_count", std::to_string(b.allocation_block_count));
  h.set("allocation_body", names.render(b.allocation));
  const auto potential = [&](const PotentialBody& p) { return names.render_potential(p.body, p.phi, p.outputs); };
  h.set("phi_s_body", potential(b.phi_s));
  h.set("phi_s_gradient_body", potential(b.phi_s_gradient));
  h.set("phi_s_derivatives_body", potential(b.phi_s_derivatives));
  h.set("profile_body", names.render(b.profile));
  h.set("targets_body", names.render(b.targets));
  h.set("initial_state_body", names.render(b.initial_state));
  // One case per switching configuration r_σ.
  mstch::data cases{mstch::data::type::list};
  for (std::size_t k = 0; k < b.switching_cases.size(); ++k) {
    mstch::data c;
    c.set("index", std::to_string(k));
    c.set("body", b.switching_cases[k].render());
    cases.push_back(c);
  }
  h.set_list("switching_cases", cases, {"index", "body"});
}

}  // namespace

HeaderData header_view(const Model& model, const Decomposition& d, const ControllerPlan& plan,
                       const EmitOptions& options, const StoredPatterns& patterns, const SystemNames& names,
                       const SystemBodies& bodies) {
  const ControlTerms& c = plan.terms();
  HeaderData h;
  add_dimensions(h, model, d, c, options);
  add_structure(h, d, patterns);
  add_names(h, model);
  add_parameters_and_gains(h, model, c);
  add_settings(h, model, plan);
  add_function_bodies(h, names, d, bodies);
  add_uncertainty(h, names, model, plan.uncertainty(), bodies);
  add_traction(h, names, model, bodies);
  add_obstacles(h, model);
  return h;
}

}  // namespace pcdgen
