#pragma once
// One agent's terms, run over all agents. A stacked system (Sec. V-C) repeats the agent
// template N times; its generated bodies, unrolled, grow with N and so do their compile time and
// their cost per robot. When it is proved that every agent's outputs are agent 1's with agent 1's
// names replaced by agent k's, and that the entries each agent reads and writes are at indices
// affine in k, the body is emitted as agent 1's terms in a loop over k; outputs that involve no
// agent or several (couplings) follow, unrolled.
#include <ginac/ginac.h>

#include <map>
#include <optional>
#include <set>
#include <string>

#include "emit/function_body.hpp"

namespace pcdgen {

// The 0-based agent of each agent-specific symbol of a body: its inputs' symbols and its fixed
// names' (per-agent parameters, `P.p_m[k]`). Symbols not listed are shared by all agents.
using AgentOf = std::map<GiNaC::ex, int, GiNaC::ex_is_less>;

// The body as a loop over `agents` agents, or nothing when the structure is not proved (a target
// or source that is not `name(i)` / `name[i]`, agents that differ in shape or expression, indices
// not affine in the agent, or no output that belongs to one agent). The proof is exact: agent k's
// expression minus agent 1's with the names replaced is identically zero.
std::optional<std::string> render_over_agents(const FunctionBody& body, const AgentOf& agent_of, int agents);

// The agents whose symbols occur in e.
void agents_in(const GiNaC::ex& e, const AgentOf& agent_of, std::set<int>& found);

// a − b is identically zero (a structural test, then the exact one of symbolic/simplify.hpp).
bool equal_exactly(const GiNaC::ex& a, const GiNaC::ex& b);

}  // namespace pcdgen
