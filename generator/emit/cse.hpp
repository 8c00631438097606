#pragma once
// Common-subexpression elimination over a set of expressions to emit together. Every repeated
// compound subexpression, and every function call (so sin θ and cos θ are computed once, into
// locals, which also lets the compiler fuse them into sincos), becomes a temporary.
#include <ginac/ginac.h>

#include <string>
#include <vector>

namespace pcdgen {

struct Temporary {
  GiNaC::symbol name;
  GiNaC::ex value;  // in terms of inputs and earlier temporaries
};

struct CseResult {
  std::vector<Temporary> temporaries;  // in dependency order
  std::vector<GiNaC::ex> outputs;      // the inputs, rewritten over the temporaries
};

// `prefix` names the temporaries prefix0, prefix1, ... (must not clash with other names).
CseResult eliminate_common_subexpressions(const std::vector<GiNaC::ex>& outputs, const std::string& prefix);

}  // namespace pcdgen
