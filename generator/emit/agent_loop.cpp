#include "emit/agent_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <regex>
#include <set>
#include <tuple>
#include <vector>

#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

// `base(index)` or `base[index]`, such as q(3), k.S.values[5], P.p_m[2].
struct Indexed {
  std::string base;
  char open = '(';
  long index = 0;
};

std::optional<Indexed> parse_indexed(const std::string& text) {
  static const std::regex form(R"(^([A-Za-z_][A-Za-z0-9_.]*)([\(\[])([0-9]+)[\)\]]$)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) return std::nullopt;
  if ((m[2] == "(") != (text.back() == ')')) return std::nullopt;
  return Indexed{m[1], m[2].str()[0], std::stol(m[3])};
}

// base(first + stride·agent), written as a C++ index expression over the loop variable.
std::string at_agent(const Indexed& first, long stride) {
  const std::string term = stride == 1 ? "agent" : fmt::format("{} * agent", stride);
  const std::string index = first.index == 0 ? term : fmt::format("{} + {}", term, first.index);
  return fmt::format("{}{}{}{}", first.base, first.open, index, first.open == '(' ? ')' : ']');
}

// Items of one agent grouped by base and sorted by index: item j of group `base` is the agent's
// j-th entry of that array. Two agents correspond when their groups have the same bases and sizes.
template <class Item>
using Groups = std::map<std::pair<std::string, char>, std::vector<std::pair<long, Item>>>;

template <class Item>
bool same_shape(const Groups<Item>& a, const Groups<Item>& b) {
  if (a.size() != b.size()) return false;
  for (auto ia = a.begin(), ib = b.begin(); ia != a.end(); ++ia, ++ib)
    if (ia->first != ib->first || ia->second.size() != ib->second.size()) return false;
  return true;
}

// The stride of entry j of every group across agents: index(k) = index(0) + stride·k for every k,
// stride > 0; false if some entry is not affine in k.
template <class Item>
bool affine_strides(const std::vector<Groups<Item>>& per_agent,
                    std::map<std::pair<std::string, char>, std::vector<long>>& strides) {
  const int agents = static_cast<int>(per_agent.size());
  for (const auto& [key, first] : per_agent[0]) {
    std::vector<long>& s = strides[key];
    for (std::size_t j = 0; j < first.size(); ++j) {
      const long stride = per_agent[1].at(key)[j].first - first[j].first;
      if (stride <= 0) return false;
      for (int k = 2; k < agents; ++k)
        if (per_agent[k].at(key)[j].first != first[j].first + stride * k) return false;
      s.push_back(stride);
    }
  }
  return true;
}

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

}  // namespace

std::optional<std::string> render_over_agents(const FunctionBody& body, const AgentOf& agent_of, int agents) {
  if (agents < 2 || !body.loop.empty()) return std::nullopt;
  // The agent-specific symbols by agent: the inputs (source q(3)) and the fixed names (P.p_m[2]).
  std::vector<Groups<ex>> symbols(agents);
  auto add_symbol = [&](const ex& symbol, const std::string& source) {
    const auto it = agent_of.find(symbol);
    if (it == agent_of.end()) return true;
    const auto where = parse_indexed(source);
    if (!where || it->second < 0 || it->second >= agents) return false;
    symbols[it->second][{where->base, where->open}].emplace_back(where->index, symbol);
    return true;
  };
  for (const auto& in : body.inputs)
    if (!add_symbol(in.symbol, in.source)) return std::nullopt;
  for (const auto& [symbol, name] : body.fixed_names)
    if (!add_symbol(symbol, name)) return std::nullopt;
  // The outputs of exactly one agent, by agent; the rest (no agent, or a coupling of several).
  std::vector<Groups<ex>> outputs(agents);
  FunctionBody rest = body;
  rest.outputs.clear();
  rest.zero_first.clear();
  rest.temporary_prefix = "e";  // beside the loop body's t0, t1, ...
  for (const auto& o : body.outputs) {
    std::set<int> involved;
    agents_in(o.value, agent_of, involved);
    const auto where = parse_indexed(o.target);
    if (!where) return std::nullopt;  // e.g. `return`: one value, nothing to run per agent
    if (involved.size() == 1)
      outputs[*involved.begin()][{where->base, where->open}].emplace_back(where->index, o.value);
    else
      rest.outputs.push_back(o);
  }
  for (auto* per_agent : {&symbols, &outputs})
    for (auto& groups : *per_agent)
      for (auto& [key, items] : groups)
        std::sort(items.begin(), items.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (outputs[0].empty()) return std::nullopt;
  for (int k = 1; k < agents; ++k)
    if (!same_shape(symbols[0], symbols[k]) || !same_shape(outputs[0], outputs[k])) return std::nullopt;
  std::map<std::pair<std::string, char>, std::vector<long>> symbol_strides, output_strides;
  if (!affine_strides(symbols, symbol_strides) || !affine_strides(outputs, output_strides)) return std::nullopt;
  // The proof: agent k's outputs are agent 1's with agent 1's symbols replaced by agent k's.
  for (int k = 1; k < agents; ++k) {
    GiNaC::exmap to_k;
    for (const auto& [key, first] : symbols[0])
      for (std::size_t j = 0; j < first.size(); ++j) to_k[first[j].second] = symbols[k].at(key)[j].second;
    for (const auto& [key, first] : outputs[0])
      for (std::size_t j = 0; j < first.size(); ++j)
        if (!equal_exactly(outputs[k].at(key)[j].second, first[j].second.subs(to_k))) return std::nullopt;
  }
  // Agent 1's terms with every index written over the loop variable.
  FunctionBody loop = body;
  loop.outputs.clear();
  loop.loop = fmt::format("for (int agent = 0; agent < {}; ++agent)", agents);
  std::map<ex, std::string, GiNaC::ex_is_less> source_at;
  for (const auto& [key, first] : symbols[0])
    for (std::size_t j = 0; j < first.size(); ++j)
      source_at[first[j].second] = at_agent({key.first, key.second, first[j].first}, symbol_strides.at(key)[j]);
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
          {at_agent({key.first, key.second, first[j].first}, output_strides.at(key)[j]), first[j].second});
  std::string code =
      body.indent +
      "// Agent 1's terms, run for every agent k (proved the same at generation): agent 1's names stand\n" +
      body.indent + "// for agent k's.\n";
  code += loop.render();
  if (!rest.outputs.empty()) code += rest.render();
  return code;
}

}  // namespace pcdgen
