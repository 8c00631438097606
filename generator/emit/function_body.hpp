#pragma once
// The body of one emitted function: bind the inputs it uses to locals, compute CSE temporaries,
// then assign the outputs. Only inputs that occur are bound, so the code is warning-free.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "emit/cpp_printer.hpp"
#include "emit/indexed.hpp"

namespace pcdgen {

struct InputBinding {
  GiNaC::ex symbol;
  std::string local;  // C++ local name, e.g. "q_theta" (emit/mangle.hpp)
  Indexed source;     // the entry it reads, e.g. q(3)
};

struct OutputAssignment {
  std::optional<Indexed> target;  // e.g. d.Hs.values[4]; nothing: the function's return value
  GiNaC::ex value;
};

// Symbols printed as given, with no binding: parameters, gains, time (P.p_m[2], G.g_ks, t).
using FixedNames = std::map<GiNaC::ex, Indexed, GiNaC::ex_is_less>;

struct FunctionBody {
  std::vector<InputBinding> inputs;
  FixedNames fixed_names;
  std::vector<Indexed> zero_first;  // whole arrays set to zero before the assignments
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
  // After an output to an entry of base, the call observer(entry): checks made as the outputs are written
  // (e.g. {"dv", "check.dv"}, runtime/pcdgen/runtime.hpp's DiagonalDynamicsCheck).
  std::map<std::string, std::string> observers;
  // Bases whose outputs only go to their observer, with no store (Hs's pivots: observer(value)).
  std::set<std::string> observed_only;

  std::string render() const;  // throws std::runtime_error on an unknown symbol
};

}  // namespace pcdgen
