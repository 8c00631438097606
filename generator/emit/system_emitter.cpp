#include "emit/system_emitter.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numeric>

#include "emit/allocation.hpp"
#include "emit/function_body.hpp"
#include "emit/mangle.hpp"
#include "emit/template_renderer.hpp"
#include "io/text.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;
namespace mstch = kainjow::mustache;

bool is_list_gain(const std::string& name) { return name == "bs" || name == "kp" || name == "kd"; }

// The C++ names of every spec symbol, mangled per kind (emit/mangle.hpp), so no spec name can
// collide with a macro, a keyword or generated code.
struct Names {
  std::vector<InputBinding> q_inputs, dq_inputs;
  CppNames fixed;

  explicit Names(const Model& model) {
    for (unsigned i = 0; i < model.n(); ++i) {
      const NamedSymbol& c = i < model.ns() ? model.s[i] : model.r[i - model.ns()];
      const NamedSymbol& v = i < model.ns() ? model.ds[i] : model.dr[i - model.ns()];
      q_inputs.push_back({c.symbol, coordinate_local(c.name), fmt::format("q({})", i)});
      dq_inputs.push_back({v.symbol, velocity_local(v.name), fmt::format("dq({})", i)});
    }
    for (const auto& p : model.parameters) fixed[p.name.symbol] = "P." + parameter_field(p.name.name);
    // bs, kp and kd are the runtime's diagonal gains (Gains::bs, ...), given as one scalar.
    for (const auto& g : model.control.gains)
      fixed[g.name.symbol] = is_list_gain(g.name.name) ? "G." + g.name.name + "[0]" : "G." + gain_field(g.name.name);
    fixed[model.time] = "t";
  }
};

void assign_matrix(FunctionBody& body, const std::string& target, const matrix& m) {
  body.zero_first.push_back(target);
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j)
      if (!m(i, j).is_zero()) {
        const std::string index = m.cols() == 1 ? fmt::format("({})", i) : fmt::format("({}, {})", i, j);
        body.outputs.push_back({target + index, m(i, j)});
      }
}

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

EmittedFiles emit_system(const Model& model, const Decomposition& d, const ControlTerms& c,
                         const EmitOptions& options) {
  const Names names(model);
  mstch::data data;
  std::set<std::string> keys;
  auto set = [&](const std::string& key, const std::string& value) {
    data.set(key, value);
    keys.insert(key);
  };
  const unsigned n = model.n(), ns = model.ns(), nr = model.nr(), nu = d.Ds.cols();
  set("version", PCDGEN_VERSION);
  set("spec_file", comment_safe(options.spec_file));
  set("spec_hash", options.spec_hash);
  set("system", model.system);  // the spec's name, for comments and Model::name
  set("namespace", system_namespace(model.system));
  set("runtime_version", std::to_string(kRuntimeVersion));
  set("n", std::to_string(n));
  set("ns", std::to_string(ns));
  set("nr", std::to_string(nr));
  set("p", std::to_string(model.p()));
  set("nu", std::to_string(nu));
  set("nv", std::to_string(nu + nr));
  set("ni", std::to_string(model.inputs.size()));
  set("switching_count", std::to_string(c.switching.size()));
  set("beta_zero", d.beta_zero ? "true" : "false");
  auto diagonal = [](const matrix& m) {
    for (unsigned i = 0; i < m.rows(); ++i)
      for (unsigned j = 0; j < m.cols(); ++j)
        if (i != j && !is_zero_exactly(m(i, j))) return false;
    return true;
  };
  // Sparsity patterns (exact zero tests), row-major, for the runtime's pattern products.
  auto pattern = [&](const std::string& key, const matrix& m) {
    std::vector<std::string> entries;
    for (unsigned i = 0; i < m.rows(); ++i)
      for (unsigned j = 0; j < m.cols(); ++j)
        if (!is_zero_exactly(m(i, j))) entries.push_back(fmt::format("{{{}, {}}}", i, j));
    set(key + "_nnz", std::to_string(entries.size()));
    set(key + "_pattern", joined(entries));
  };
  pattern("S", d.S);
  pattern("Ds", d.Ds);
  pattern("Qs", d.Qs);
  pattern("Qsr", d.Qsr);
  pattern("Qrs", d.Qrs);
  pattern("Qr", d.Qr);
  pattern("Hr", d.Hr);
  pattern("B", c.B);
  set("Hs_diagonal", diagonal(d.Hs) ? "true" : "false");
  set("Hr_diagonal", diagonal(d.Hr) ? "true" : "false");
  set("coordinate_names", quoted(model.s, model.r));
  set("velocity_names", quoted(model.ds, model.dr));
  set("input_names", quoted(model.inputs));
  std::vector<std::string> angles;
  for (bool a : c.r_is_angle) angles.push_back(a ? "true" : "false");
  set("r_is_angle", joined(angles));

  mstch::data parameters{mstch::data::type::list};
  std::vector<std::string> parameter_names, parameter_cases;
  for (const auto& p : model.parameters) {
    mstch::data item;
    item.set("field", parameter_field(p.name.name));
    item.set("value", cpp_double(p.value));
    std::string comment = p.name.name;
    if (!p.unit.empty()) comment += " [" + p.unit + "]";
    if (!p.description.empty()) comment += " " + p.description;
    item.set("comment", comment_safe(comment));
    parameters.push_back(item);
    parameter_cases.push_back(
        fmt::format("      case {}: return P.{};\n", parameter_names.size(), parameter_field(p.name.name)));
    parameter_names.push_back("\"" + p.name.name + "\"");
  }
  data.set("parameters", parameters);
  mstch::data gains{mstch::data::type::list};
  std::vector<std::string> gain_names, gain_cases;
  for (const auto& g : model.control.gains) {
    if (is_list_gain(g.name.name)) continue;
    mstch::data item;
    item.set("field", gain_field(g.name.name));
    item.set("name", g.name.name);
    item.set("value", cpp_double(g.value));
    gains.push_back(item);
    gain_cases.push_back(fmt::format("      case {}: return G.{};\n", gain_names.size(), gain_field(g.name.name)));
    gain_names.push_back("\"" + g.name.name + "\"");
  }
  data.set("gains", gains);
  set("parameter_count", std::to_string(parameter_names.size()));
  set("parameter_names", joined(parameter_names));
  set("parameter_cases", std::accumulate(parameter_cases.begin(), parameter_cases.end(), std::string()));
  set("gain_count", std::to_string(gain_names.size()));
  set("gain_names", joined(gain_names));
  set("gain_cases", std::accumulate(gain_cases.begin(), gain_cases.end(), std::string()));
  keys.insert({"parameters", "gains", "field", "name", "value", "comment"});
  set("bs", doubles(c.bs));
  set("kp", doubles(c.kp));
  set("kd", doubles(c.kd));
  set("pbvc_stop_kappa", cpp_double(c.stop_kappa_pbvc.value_or(1e-3)));
  set("pbvc_stop_phi", cpp_double(c.stop_phi_pbvc.value_or(1e-2)));
  set("pbsc_stop_kappa", cpp_double(c.stop_kappa_pbsc.value_or(1e-3)));
  set("pbsc_stop_phi", cpp_double(c.stop_phi_pbsc.value_or(1e-2)));
  // Theorem 3's thresholds where they could be computed (analysis/switching_thresholds.hpp), else
  // the spec's values with no separation and no Lemma 2 bound (0: unknown), which the summary flags.
  const bool th = c.thresholds && c.thresholds->available;
  set("pbsc_delta_m", cpp_double(th ? c.thresholds->delta_m : c.pbsc_delta_m.value_or(0.05)));
  set("pbsc_eps_v", cpp_double(th ? c.thresholds->eps_v : c.pbsc_eps_v.value_or(0.05)));
  set("pbsc_separation", cpp_double(th ? c.thresholds->separation : 0.0));
  set("pbsc_manifold_separation", cpp_double(th ? c.thresholds->D : 0.0));
  set("pbsc_eps_v_bound", cpp_double(th ? c.thresholds->eps_v_bound : 0.0));
  set("pbsc_eps_r", cpp_double(c.pbsc_eps_r.value_or(0.05)));
  set("pbsc_eps_dr", cpp_double(c.pbsc_eps_dr.value_or(0.1)));
  set("pbsc_settle", c.pbsc_settle.value_or(true) ? std::string("true") : std::string("false"));
  set("pbsc_thresholds_note", !c.thresholds ? std::string("no switching set of two or more configurations")
                              : th          ? fmt::format("D: {}; δm: {}; εv: {}", c.thresholds->D_source,
                                                          c.thresholds->delta_m_source, c.thresholds->eps_v_source)
                                            : c.thresholds->reason);

  // One function body per emitted function: its outputs (target, matrix), CSE'd together.
  using Outputs = std::vector<std::pair<std::string, const matrix*>>;
  auto emit_body = [&](const std::string& key, bool velocities, const Outputs& outputs) {
    FunctionBody b = body_with(names, velocities);
    for (const auto& [target, m] : outputs) assign_matrix(b, target, *m);
    set(key, b.render());
  };
  emit_body("inertia_body", false, {{"M", &model.M}});
  emit_body("coriolis_body", true, {{"C", &d.C}});
  emit_body("constraint_body", false, {{"A_s", &model.constraint_s}});
  emit_body("kinematics_body", false, {{"k.Ds", &d.Ds}, {"k.beta", &d.beta}, {"k.S", &d.S}});
  emit_body("dynamic_terms_body", true,
            {{"d.Hs", &d.Hs}, {"d.Qs", &d.Qs}, {"d.Hr", &d.Hr}, {"d.Qr", &d.Qr}, {"d.Qsr", &d.Qsr}, {"d.Qrs", &d.Qrs}});
  emit_body("actuation_body", false, {{"B", &c.B}, {"tau0", &c.tau0}});
  emit_body("potential_gradient_body", false, {{"dV", &c.grad_V}});
  {
    AllocationBlocks blocks = allocation_blocks(c.StB);
    if (options.factorised_allocation) blocks.solvable = false;
    FunctionBody b = body_with(names, false);
    if (blocks.solvable) {
      add_allocation_outputs(b, c.StB, blocks);
      b.zero_first.push_back("u");
    } else {
      b.zero_first = {"u", "det", "bound"};  // the runtime factorises SᵀB instead
    }
    set("allocation_by_blocks", blocks.solvable ? "true" : "false");
    set("allocation_block_count", std::to_string(blocks.solvable ? blocks.rows.size() : 1));
    set("allocation_body", b.render());
  }
  {
    FunctionBody b = body_with(names, false);
    b.outputs.push_back({"return", c.phi_s});
    set("phi_s_body", b.render());
  }
  emit_body("phi_s_derivatives_body", false, {{"grad", &c.grad_phi}, {"hess", &c.hess_phi}});
  emit_body("profile_body", false, {{"ro", &c.ro}, {"dro", &c.dro}, {"ddro", &c.ddro}});
  emit_body("targets_body", false, {{"pbvc", &c.target_pbvc}, {"pbsc", &c.target_pbsc}});
  {
    matrix q0(n, 1), dq0(n, 1);
    for (unsigned i = 0; i < n; ++i) q0(i, 0) = model.simulation.q0[i], dq0(i, 0) = model.simulation.dq0[i];
    emit_body("initial_state_body", false, {{"q0", &q0}, {"dq0", &dq0}});
  }
  {
    // Only what differs from an ideal actuator is written; the runtime struct's defaults are
    // the unlimited values.
    std::vector<std::string> items;
    for (const ActuatorSetup& a : model.actuators) {
      std::vector<std::string> fields;
      auto field = [&](const char* key, double v, bool differs) {
        if (differs) fields.push_back(fmt::format(".{} = {}", key, cpp_double(v)));
      };
      field("torque_limit", a.torque_limit, std::isfinite(a.torque_limit));
      field("gear_ratio", a.gear_ratio, a.gear_ratio != 1);
      field("stall_torque", a.stall_torque, std::isfinite(a.stall_torque));
      field("no_load_speed", a.no_load_speed, std::isfinite(a.no_load_speed));
      field("lag", a.lag, a.lag != 0);
      if (a.delay != 0) fields.push_back(fmt::format(".delay = {}", a.delay));
      items.push_back(fields.empty() ? "{}" : "{" + joined(fields) + "}");
    }
    set("actuators", joined(items));
  }
  set("t_final", cpp_double(model.simulation.t_final));
  set("dt", cpp_double(model.simulation.dt));
  set("control_rate", cpp_double(model.simulation.control_rate));
  {
    const auto& rv = model.simulation.realism_values;
    auto value = [&](const char* key, double fallback) {
      const auto it = rv.find(key);
      return it == rv.end() ? fallback : it->second;
    };
    set("realism_enabled", model.simulation.realism ? "true" : "false");
    set("realism_parameter_spread", cpp_double(value("parameter_spread", 0)));
    set("realism_noise_s", cpp_double(value("noise_s", 0)));
    set("realism_noise_r", cpp_double(value("noise_r", 0)));
    set("realism_quantum_s", cpp_double(value("quantum_s", 0)));
    set("realism_quantum_r", cpp_double(value("quantum_r", 0)));
    set("realism_velocity_filter_hz", cpp_double(value("velocity_filter_hz", 0)));
    const double u_max = value("u_max", 0);
    set("realism_u_max", u_max > 0 ? cpp_double(u_max) : "std::numeric_limits<double>::infinity()");
    set("realism_coulomb", cpp_double(value("coulomb", 0)));
    std::string overrides;
    for (const auto& [name, value] : model.control.pbvc_gains)
      overrides += fmt::format("    if (controller == 0) G.{} = {};\n", gain_field(name), cpp_double(value));
    for (const auto& [name, value] : model.control.pbsc_gains)
      overrides += fmt::format("    if (controller == 1) G.{} = {};\n", gain_field(name), cpp_double(value));
    set("controller_gain_overrides", overrides);
  }
  {
    std::string cases;
    for (std::size_t k = 0; k < c.switching.size(); ++k) {
      FunctionBody b = body_with(names, false);
      b.indent = "        ";
      for (unsigned i = 0; i < nr; ++i)
        if (!c.switching[k](i, 0).is_zero()) b.outputs.push_back({fmt::format("r({})", i), c.switching[k](i, 0)});
      cases += fmt::format("      case {}: {{\n{}        break;\n      }}\n", k, b.render());
    }
    set("switching_body", cases);
  }
  EmittedFiles files;
  files[model.system + "/" + model.system + ".hpp"] = render_template("system.hpp.mustache", data, keys);
  return files;
}

}  // namespace pcdgen
