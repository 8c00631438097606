#pragma once
// Entries of the generated code's arrays as data: `q(3)`, `M(2, 5)`, `k.S.values[5]`, `P.p_m[2]`,
// `dQ[1](0, 2)`, a whole name such as `phi` or `P.p_c`, and the same entries written over a loop
// variable (`q(2 * agent + 1)`, `hess.values[hess_at0[e][1]]`). The agent and edge loops
// (emit/agent_loop.hpp, emit/edge_loop.hpp) read the array and the index from the fields and
// rewrite them; the C++ text is written once, by text(), when a body is rendered.
#include <compare>
#include <optional>
#include <string>
#include <vector>

namespace pcdgen {

using Index = std::vector<long>;

// One index: first + stride·variable, or, with a table, table[variable][column]. A constant when
// the variable is empty. Variables and tables are names the loops emit, never spec text.
struct IndexTerm {
  long first = 0;
  long stride = 0;
  std::string variable;  // a loop variable of the emitted code: `agent`, `a`, `b`, `e`
  std::string table;     // a constexpr table the loop emits beside it (`hess_at0`)
  long column = 0;
  auto operator<=>(const IndexTerm&) const = default;
};

struct Indexed {
  std::string base;              // an array or a name the emitter owns: `q`, `k.S.values`, `P.p_m`, `phi`
  std::optional<long> element;   // `dQ[1](0, 2)`: an entry of the second of the matrices dQ
  char open = '(';               // `base(i, j)` or `base[i]`
  std::vector<IndexTerm> index;  // empty: the whole name (or, with an element, the whole matrix)

  auto operator<=>(const Indexed&) const = default;
  // The indices, when none is over a loop variable.
  std::optional<Index> constant() const;
  // As C++: `q(3)`, `P.p_m[agent]`, `dQ[1](0, 2)`, `phi`.
  std::string text() const;
};

// base(i, ...) or base[i] with constant indices; a whole name.
Indexed entry(std::string base, const Index& index, char open = '(');
Indexed whole(std::string base);

// base(first + stride·variable, ...).
Indexed at_variable(std::string base, char open, const Index& first, const Index& stride, const std::string& variable);

// The stride when index(k) = index(0) + stride·k for k = 0 … N − 1, with stride ≥ 0 and not zero
// (so the N indices are distinct); nothing otherwise.
std::optional<Index> affine_stride(const std::vector<Index>& at);

}  // namespace pcdgen
