#pragma once
// The body of one emitted function: bind the inputs it uses to locals, compute CSE temporaries,
// then assign the outputs. Only inputs that occur are bound, so the code is warning-free.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "emit/cpp_printer.hpp"

namespace pcdgen {

struct InputBinding {
  GiNaC::ex symbol;
  std::string local;   // C++ local name, e.g. "q_theta" (emit/mangle.hpp)
  std::string source;  // C++ expression it reads, e.g. "q(3)"
};

struct OutputAssignment {
  std::string target;  // e.g. "out.Hs(0, 0)" or "return"
  GiNaC::ex value;
};

struct FunctionBody {
  std::vector<InputBinding> inputs;
  CppNames fixed_names;                 // symbols printed as given (e.g. "P.p_m"); need no binding
  std::vector<std::string> zero_first;  // targets set to zero before the assignments
  std::vector<OutputAssignment> outputs;
  std::string indent = "    ";
  std::string temporary_prefix = "t";  // t0, t1, ...
  // A loop header such as "for (int agent = 0; agent < 4; ++agent)": the inputs, the outputs and
  // every temporary that depends on an input or on a `loop_variant` name go inside the loop; the
  // temporaries that depend on neither are computed once, before it (emit/agent_loop.hpp).
  std::string loop;
  std::vector<GiNaC::ex> loop_variant;
  std::string loop_prologue;  // lines at the top of the loop body (an edge's agents, emit/edge_loop.hpp)
  bool accumulate = false;    // outputs added to their targets (+=), not assigned
  // After an output to base(i), the call observer(base(i)): checks made as the outputs are written
  // (e.g. {"dv", "check.dv"}, runtime/pcdgen/runtime.hpp's DiagonalDynamicsCheck).
  std::map<std::string, std::string> observers;
  // Bases whose outputs only go to their observer, with no store (Hs's pivots: observer(value)).
  std::set<std::string> observed_only;

  std::string render() const;  // throws std::runtime_error on an unknown symbol
};

}  // namespace pcdgen
