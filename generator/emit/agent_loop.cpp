#include "emit/agent_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <vector>

#include "emit/agent_slots.hpp"
#include "emit/indexed.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
// An entry at index first + stride·agent in the loop over the agents.
Indexed at_agent(const std::string& base, char open, const Index& first, const Index& stride) {
  return at_variable(base, open, first, stride, "agent");
}

// Outputs of one agent by array, sorted by index: item j of an array is the agent's j-th entry of
// it. Two agents correspond when they have the same arrays with as many entries each (their
// symbols are matched alike, by emit/agent_slots.hpp).
using Key = ArrayKey;
template <class Item>
using Groups = std::map<Key, std::vector<std::pair<Index, Item>>>;

template <class Item>
bool same_shape(const Groups<Item>& a, const Groups<Item>& b) {
  if (a.size() != b.size()) return false;
  for (auto ia = a.begin(), ib = b.begin(); ia != a.end(); ++ia, ++ib)
    if (ia->first != ib->first || ia->second.size() != ib->second.size()) return false;
  return true;
}

// The stride of entry j of every array across the agents; false if some entry is not affine.
template <class Item>
bool affine_strides(const std::vector<Groups<Item>>& per_agent, std::map<Key, std::vector<Index>>& strides) {
  for (const auto& [key, first] : per_agent[0])
    for (std::size_t j = 0; j < first.size(); ++j) {
      std::vector<Index> at;
      for (const auto& groups : per_agent) at.push_back(groups.at(key)[j].first);
      const auto stride = affine_stride(at);
      if (!stride) return false;
      strides[key].push_back(*stride);
    }
  return true;
}

struct KeyValueLess {
  bool operator()(const std::pair<Key, ex>& a, const std::pair<Key, ex>& b) const {
    if (a.first != b.first) return a.first < b.first;
    return GiNaC::ex_is_less()(a.second, b.second);
  }
};

}  // namespace

void agents_in(const ex& e, const AgentOf& agent_of, std::set<int>& found) {
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    const auto it = agent_of.find(e);
    if (it != agent_of.end()) found.insert(it->second);
    return;
  }
  for (std::size_t i = 0; i < e.nops(); ++i) agents_in(e.op(i), agent_of, found);
}

bool equal_exactly(const ex& a, const ex& b) {
  const ex difference = a - b;
  return difference.is_zero() || is_zero_exactly(difference);
}

std::optional<std::string> render_over_agents(const FunctionBody& body, const AgentOf& agent_of, int agents) {
  if (agents < 2 || !body.loop.empty()) return std::nullopt;
  // The agent-specific symbols, slot by slot: the inputs (source q(3)) and the fixed names (P.p_m[2]).
  const auto slots = agent_slots(body, agent_of, agents);
  if (!slots) return std::nullopt;
  // The outputs of exactly one agent, by agent; those of no agent, by array and value; the rest
  // (couplings of several agents).
  std::vector<Groups<ex>> outputs(agents);
  // In the order of first appearance: GiNaC's order of expressions changes from run to run.
  std::vector<std::pair<std::pair<Key, ex>, std::vector<Index>>> repeated;
  std::map<std::pair<Key, ex>, std::size_t, KeyValueLess> repeated_at;
  FunctionBody rest = body;
  rest.outputs.clear();
  rest.zero_first.clear();
  rest.temporary_prefix = "e";  // beside the loop body's t0, t1, ...
  for (const auto& o : body.outputs) {
    std::set<int> involved;
    agents_in(o.value, agent_of, involved);
    // One entry of one array, at constant indices: not the return value (one value, nothing to
    // run per agent), a whole name, or an entry of one of several matrices (dQ[k]).
    const auto index = o.target ? o.target->constant() : std::nullopt;
    if (!index || index->empty() || index->size() > (o.target->open == '(' ? 2u : 1u) || o.target->element)
      return std::nullopt;
    const Key key{o.target->base, o.target->open};
    if (involved.size() == 1)
      outputs[*involved.begin()][key].emplace_back(*index, o.value);
    else if (involved.empty()) {
      const std::pair<Key, ex> key_value{key, o.value};
      const auto [at, inserted] = repeated_at.emplace(key_value, repeated.size());
      if (inserted) repeated.push_back({key_value, {}});
      repeated[at->second].second.push_back(*index);
    } else
      rest.outputs.push_back(o);
  }
  for (auto& groups : outputs)
    for (auto& [key, items] : groups)
      std::sort(items.begin(), items.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (outputs[0].empty()) return std::nullopt;
  for (int k = 1; k < agents; ++k)
    if (!same_shape(outputs[0], outputs[k])) return std::nullopt;
  std::map<Key, std::vector<Index>> output_strides;
  if (!affine_strides(outputs, output_strides)) return std::nullopt;
  // The proof: agent k's outputs are agent 1's with agent 1's symbols replaced by agent k's.
  for (int k = 1; k < agents; ++k) {
    const GiNaC::exmap to_k = slots->rename(0, k);
    for (const auto& [key, first] : outputs[0])
      for (std::size_t j = 0; j < first.size(); ++j)
        if (!equal_exactly(outputs[k].at(key)[j].second, first[j].second.subs(to_k))) return std::nullopt;
  }
  // Agent 1's terms with every index written over the loop variable.
  FunctionBody loop = body;
  loop.outputs.clear();
  loop.loop = fmt::format("for (int agent = 0; agent < {}; ++agent)", agents);
  std::map<ex, Indexed, GiNaC::ex_is_less> source_at;
  for (const auto& [key, first] : slots->of[0])
    for (std::size_t j = 0; j < first.size(); ++j) source_at[first[j].second] = slots->at({key, j}, "agent");
  std::vector<InputBinding> inputs;
  for (const auto& in : body.inputs) {
    const auto it = agent_of.find(in.symbol);
    if (it == agent_of.end())
      inputs.push_back(in);  // shared: bound in the loop all the same
    else if (it->second == 0)
      inputs.push_back({in.symbol, in.local, source_at.at(in.symbol)});
  }
  loop.inputs = inputs;
  for (auto& [symbol, name] : loop.fixed_names) {
    const auto it = agent_of.find(symbol);
    if (it == agent_of.end() || it->second != 0) continue;
    name = source_at.at(symbol);
    loop.loop_variant.push_back(symbol);
  }
  for (const auto& [key, first] : outputs[0])
    for (std::size_t j = 0; j < first.size(); ++j)
      loop.outputs.push_back(
          {at_agent(key.first, key.second, first[j].first, output_strides.at(key)[j]), first[j].second});
  // A value of no agent written c·N times (SᵀB's 1/rw, S's ones) goes into the loop when its
  // sorted indices form c runs affine in the agent (entries j, j + c, j + 2c, ...).
  const auto N = static_cast<std::size_t>(agents);
  for (const auto& [key_value, indices] : repeated) {
    const auto& [key, value] = key_value;
    std::vector<Index> sorted = indices;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t runs = sorted.size() % N == 0 ? sorted.size() / N : 0;
    std::vector<std::pair<Index, Index>> found;  // (first, stride) of each run
    for (std::size_t j = 0; j < runs; ++j) {
      std::vector<Index> at;
      for (std::size_t k = 0; k < N; ++k) at.push_back(sorted[j + runs * k]);
      if (const auto stride = affine_stride(at)) found.emplace_back(at[0], *stride);
    }
    if (runs > 0 && found.size() == runs) {
      for (const auto& [first, stride] : found)
        loop.outputs.push_back({at_agent(key.first, key.second, first, stride), value});
    } else {
      for (const auto& index : indices)
        rest.outputs.push_back({at_agent(key.first, key.second, index, Index(index.size(), 0)), value});
    }
  }
  std::string code =
      body.indent +
      "// Agent 1's terms, run for every agent k (proved the same at generation): agent 1's names stand\n" +
      body.indent + "// for agent k's.\n";
  code += loop.render();
  if (!rest.outputs.empty()) code += rest.render();
  return code;
}

}  // namespace pcdgen
