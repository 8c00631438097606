#pragma once
// Entries of the generated code's arrays as the emitter names them (`q(3)`, `M(2, 5)`,
// `k.S.values[5]`, `P.p_m[2]`), and the same entries written over a loop variable
// (`q(2 * agent + 1)`): what the agent and edge loops (emit/agent_loop.hpp, emit/edge_loop.hpp)
// prove affine and rewrite.
#include <optional>
#include <string>
#include <vector>

namespace pcdgen {

using Index = std::vector<long>;

// `base(i)`, `base(i, j)` or `base[i]`.
struct Indexed {
  std::string base;
  char open = '(';
  Index index;
};

std::optional<Indexed> parse_indexed(const std::string& text);

// base(first + stride·variable, ...), each index a C++ expression over the loop variable.
std::string at_variable(const std::string& base, char open, const Index& first, const Index& stride,
                        const std::string& variable);

// The stride when index(k) = index(0) + stride·k for k = 0 … N − 1, with stride ≥ 0 and not zero
// (so the N indices are distinct); nothing otherwise.
std::optional<Index> affine_stride(const std::vector<Index>& at);

}  // namespace pcdgen
