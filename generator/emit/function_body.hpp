#pragma once
// The body of one emitted function: bind the inputs it uses to locals, compute CSE temporaries,
// then assign the outputs. Only inputs that occur are bound, so the code is warning-free.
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

  std::string render() const;  // throws std::runtime_error on an unknown symbol
};

}  // namespace pcdgen
