#pragma once
// A formation's navigation potential ϕs over the graph's edges. The potential of a
// stacked system (Sec. V-C, eq. 36) is a sum of terms of two robots each; unrolled, its value,
// gradient and Hessian grow with the number of edges and so do their compile time and header.
// When ϕs is c · Σ terms with c of no agent, the terms of each pair of agents form an edge term,
// and edges whose terms are one edge's with the agents' names replaced (proved exactly) form a
// class run as one loop over a table of the class's (a, b). Every other term (an edge of its
// own, such as the ring's closing edge, a robot's own term) is written unrolled. The gradient and
// the Hessian are the loop terms' derivatives scattered into their entries, and are checked
// exactly against the model's ∂ϕs/∂s and ∂²ϕs/∂s² before anything is emitted.
#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "emit/agent_loop.hpp"

namespace pcdgen {

// What a body over the edges writes: ϕs itself (`return`), its gradient into `grad(i)` (i the
// index in s), and its Hessian into the stored values of `hess` by the given pattern.
struct EdgeOutputs {
  bool value = false;
  std::vector<GiNaC::ex> s;                                    // s_i: the gradient's and the Hessian's variables
  std::optional<GiNaC::matrix> gradient;                       // ∂ϕs/∂s (ns × 1) to write into grad(i), or none
  std::optional<GiNaC::matrix> hessian;                        // ∂²ϕs/∂s² to write into hess.values[k], or none
  std::vector<std::pair<unsigned, unsigned>> hessian_pattern;  // the stored entries of the Hessian
};

// The body, or nothing when the structure is not proved (no class of two edges or more, a term
// of three agents, an agent symbol not at an index affine in the agent, a derivative that does
// not agree with the model's).
std::optional<std::string> render_over_edges(const FunctionBody& base, const GiNaC::ex& phi, const EdgeOutputs& outputs,
                                             const AgentOf& agent_of, int agents);

}  // namespace pcdgen
