#pragma once
// The C++ names of a system's symbols in its generated bodies, and which agent of a stacked
// system (Sec. V-C) each belongs to: the bindings every body starts from (q(i), dq(i), the
// parameters, gains and time), the angles whose sin and cos the stage bodies are given, and the
// dispatch of a body to the agent or edge loop where that is proved (emit/agent_loop.hpp,
// emit/edge_loop.hpp), unrolled otherwise.
#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "emit/agent_loop.hpp"
#include "emit/edge_loop.hpp"
#include "emit/emit_choices.hpp"
#include "emit/function_body.hpp"
#include "model/model.hpp"

namespace pcdgen {

// bs, kp and kd are the runtime's diagonal gains (Gains::bs, ...), given as one scalar.
bool is_list_gain(const std::string& name);
// An agent's copy of a template parameter (m → m3 for agent 3) is entry 2 of the array Params::p_m:
// the agents' values of one parameter side by side, so generated loops over agents index them.
std::string template_parameter_name(const ParameterSymbol& p);
// The parameter's entry of Params: p_m, or p_m[2] for agent 3's copy.
Indexed parameter_entry(const ParameterSymbol& p);

// The C++ names of every spec symbol, mangled per kind (emit/mangle.hpp), so no spec name can
// collide with a macro, a keyword or generated code.
struct SystemNames {
  std::vector<InputBinding> q_inputs, dq_inputs;
  FixedNames fixed;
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

  SystemNames(const Model& model, const Decomposition& d, const ControlTerms& control, const EmitChoices& choices);

  // A body that reads q (and dq, with velocities) and the parameters, gains and time.
  FunctionBody body(bool velocities) const;
  // b with sin q_i and cos q_i of every angle read from the given trig instead of computed.
  void use_given_trig(FunctionBody& b) const;
  // The agent of each agent-specific symbol of b, from the entries its inputs read (q(i), v(j),
  // u(k), ...) and the per-agent parameters.
  AgentOf agent_of(const FunctionBody& b) const;

  // The body over the agents where that is proved, unrolled otherwise.
  std::string render(const FunctionBody& b) const;
  // A body of ϕs, its gradient or its Hessian: over the graph's edges when that is proved,
  // else as render(b) (a potential of each robot alone runs over the agents).
  std::string render_potential(const FunctionBody& b, const GiNaC::ex& phi, const EdgeOutputs& out) const;

 private:
  void set_agents(const Model& model, const Decomposition& d);
  void set_angles(const Model& model, const Decomposition& d, const ControlTerms& c);
};

}  // namespace pcdgen
