#include "emit/system_names.hpp"

#include <map>
#include <set>

#include "emit/mangle.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {

using GiNaC::ex;
using GiNaC::matrix;

bool is_list_gain(const std::string& name) { return name == "bs" || name == "kp" || name == "kd"; }

std::string template_parameter_name(const ParameterSymbol& p) {
  return p.name.name.substr(0, p.name.name.size() - std::to_string(p.agent).size());
}

Indexed parameter_entry(const ParameterSymbol& p) {
  if (p.agent == 0) return whole(parameter_field(p.name.name));
  return entry(parameter_field(template_parameter_name(p)), {p.agent - 1}, '[');
}

namespace {

// A member of the generated function's argument `object` (P.p_m, G.g_ks).
Indexed member_of(const std::string& object, Indexed field) {
  field.base = object + "." + field.base;
  return field;
}

}  // namespace

SystemNames::SystemNames(const Model& model, const Decomposition& d, const ControlTerms& control,
                         const EmitChoices& choices) {
  if (model.agent_count >= 2 && !choices.unrolled_agents) set_agents(model, d);
  for (unsigned i = 0; i < model.n(); ++i) {
    const NamedSymbol& c = i < model.ns() ? model.s[i] : model.r[i - model.ns()];
    const NamedSymbol& v = i < model.ns() ? model.ds[i] : model.dr[i - model.ns()];
    q_inputs.push_back({c.symbol, coordinate_local(c.name), entry("q", {i})});
    dq_inputs.push_back({v.symbol, velocity_local(v.name), entry("dq", {i})});
  }
  for (const auto& p : model.parameters) fixed[p.name.symbol] = member_of("P", parameter_entry(p));
  for (const auto& g : model.control.gains)
    fixed[g.name.symbol] =
        is_list_gain(g.name.name) ? entry("G." + g.name.name, {0}, '[') : whole("G." + gain_field(g.name.name));
  fixed[model.time] = whole("t");
  set_angles(model, d, control);
}

void SystemNames::set_agents(const Model& model, const Decomposition& d) {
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
void SystemNames::set_angles(const Model& model, const Decomposition& d, const ControlTerms& c) {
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
    trig_inputs.push_back({sin_k, angle_sin_local(k), entry("trig.sin", {k})});
    trig_inputs.push_back({cos_k, angle_cos_local(k), entry("trig.cos", {k})});
  }
}

FunctionBody SystemNames::body(bool velocities) const {
  FunctionBody b;
  b.inputs = q_inputs;
  if (velocities) b.inputs.insert(b.inputs.end(), dq_inputs.begin(), dq_inputs.end());
  b.fixed_names = fixed;
  return b;
}

void SystemNames::use_given_trig(FunctionBody& b) const {
  if (angles.empty()) return;
  for (auto& o : b.outputs) o.value = o.value.subs(to_given_trig);
  b.inputs.insert(b.inputs.end(), trig_inputs.begin(), trig_inputs.end());
}

AgentOf SystemNames::agent_of(const FunctionBody& b) const {
  // The arrays indexed by a coordinate, an input or an admissible velocity.
  enum class By { coordinate, angle, input, velocity, ur };
  static const std::map<std::string, By> arrays{{"q", By::coordinate},   {"dq", By::coordinate},
                                                {"trig.sin", By::angle}, {"trig.cos", By::angle},
                                                {"u", By::input},        {"v", By::velocity},
                                                {"dv", By::velocity},    {"rhs", By::velocity},
                                                {"us", By::velocity},    {"c.inverse_pivot", By::velocity},
                                                {"ur", By::ur}};
  AgentOf out = parameter_agent;
  for (const auto& in : b.inputs) {
    const auto array = arrays.find(in.source.base);
    const auto index = in.source.constant();
    if (array == arrays.end() || !index || index->size() != 1 || in.source.open != '(' || in.source.element ||
        (*index)[0] < 0)
      continue;
    auto i = static_cast<std::size_t>((*index)[0]);
    if (array->second == By::ur) i += ur_offset;
    if (array->second == By::angle) i = angles.at(i);
    const std::vector<int>& of = array->second == By::coordinate || array->second == By::angle ? coordinate_agent
                                 : array->second == By::input                                  ? input_agent
                                                                                               : velocity_agent;
    if (i < of.size() && of[i] >= 0) out[in.symbol] = of[i];
  }
  return out;
}

std::string SystemNames::render(const FunctionBody& b) const {
  if (agents >= 2)
    if (auto looped = render_over_agents(b, agent_of(b), agents)) return *looped;
  return b.render();
}

std::string SystemNames::render_potential(const FunctionBody& b, const ex& phi, const EdgeOutputs& out) const {
  if (agents >= 2)
    if (auto looped = render_over_edges(b, phi, out, agent_of(b), agents)) return *looped;
  return render(b);
}

}  // namespace pcdgen
