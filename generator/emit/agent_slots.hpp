#pragma once
// The agent-specific symbols of a body, slot by slot: what the agent and edge loops
// (emit/agent_loop.hpp, emit/edge_loop.hpp) both prove before they rename one agent's symbols
// into another's. Slot (array, j) is an agent's j-th entry of that array (`q`, `v`, `P.p_m`, in
// index order), the same slot for every agent, at an index affine in the agent.
#include <ginac/ginac.h>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "emit/agent_loop.hpp"
#include "emit/indexed.hpp"

namespace pcdgen {

using ArrayKey = std::pair<std::string, char>;  // the array's base and its bracket, `(` or `[`
using Slot = std::pair<ArrayKey, std::size_t>;

struct AgentSlots {
  std::vector<std::map<ArrayKey, std::vector<std::pair<Index, GiNaC::ex>>>> of;  // by agent
  std::map<ArrayKey, std::vector<Index>> first, stride;                          // by slot: agent 0's index, stride
  std::map<GiNaC::ex, std::pair<int, Slot>, GiNaC::ex_is_less> where;            // symbol → (agent, slot)

  const GiNaC::ex& symbol(int agent, const Slot& slot) const {
    return of[static_cast<std::size_t>(agent)].at(slot.first)[slot.second].second;
  }
  // The slot's entry written over a loop variable: `q(2 * agent + 1)`.
  Indexed at(const Slot& slot, const std::string& variable) const;
  // Agent a0's symbols → a's (simultaneous).
  GiNaC::exmap rename(int a0, int a) const;
  // Agent a0's symbols → a's and b0's → b's (simultaneous).
  GiNaC::exmap rename(int a0, int b0, int a, int b) const;
};

// The slots of every agent-specific symbol of the body (its inputs and fixed names), or nothing
// when a symbol's source is not one entry `name(i)` / `name[i]`, the agents differ in arrays or in the
// number of entries of one, or some slot's index is not affine in the agent.
std::optional<AgentSlots> agent_slots(const FunctionBody& body, const AgentOf& agent_of, int agents);

}  // namespace pcdgen
