#include "emit/edge_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "emit/agent_slots.hpp"
#include "emit/indexed.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

// ϕ = factor · Σ terms with the factor of no agent; nothing if ϕ has no such form.
std::optional<std::pair<ex, std::vector<ex>>> as_sum(const ex& phi, const AgentOf& agent_of) {
  if (GiNaC::is_a<GiNaC::add>(phi)) return std::pair<ex, std::vector<ex>>{1, {phi.begin(), phi.end()}};
  if (!GiNaC::is_a<GiNaC::mul>(phi)) return std::nullopt;
  ex factor = 1, sum;
  for (const ex& f : phi) {
    std::set<int> agents;
    agents_in(f, agent_of, agents);
    if (agents.empty())
      factor *= f;
    else if (GiNaC::is_a<GiNaC::add>(f) && sum.is_zero())
      sum = f;
    else
      return std::nullopt;
  }
  if (sum.is_zero()) return std::nullopt;
  return std::pair<ex, std::vector<ex>>{factor, {sum.begin(), sum.end()}};
}

// One edge's term and the edges (a, b) whose terms are it with (a0, b0)'s names replaced by theirs.
struct EdgeClass {
  int a0, b0;
  ex term;
  std::vector<std::pair<int, int>> edges;
};

// How many classes a new edge is compared with: a graph whose edges all differ (offsets of their
// own) gets no loop, and must not cost a comparison per pair of edges.
constexpr std::size_t compared_classes = 4;

std::vector<EdgeClass> edge_classes(const std::map<std::pair<int, int>, ex>& edge_terms, const AgentSlots& slots) {
  std::vector<EdgeClass> classes;
  for (const auto& [pair, term] : edge_terms) {
    bool placed = false;
    for (std::size_t c = 0; c < classes.size() && c < compared_classes && !placed; ++c) {
      EdgeClass& k = classes[c];
      for (const auto& [a, b] : {pair, std::pair{pair.second, pair.first}}) {
        const ex renamed = k.term.subs(slots.rename(k.a0, k.b0, a, b));
        if (renamed.nops() == term.nops() && equal_exactly(term, renamed)) {
          k.edges.emplace_back(a, b);
          placed = true;
          break;
        }
      }
    }
    if (!placed) classes.push_back({pair.first, pair.second, term, {pair}});
  }
  return classes;
}

// A variable of the gradient in a class's template edge: its slot, and whether it is b0's.
struct EdgeVariable {
  Slot slot;
  bool of_b;
  ex symbol;
};

}  // namespace

std::optional<std::string> render_over_edges(const FunctionBody& base, const ex& phi, const EdgeOutputs& out,
                                             const AgentOf& agent_of, int agents) {
  if (agents < 2) return std::nullopt;
  const auto slots = agent_slots(base, agent_of, agents);
  const auto sum = slots ? as_sum(phi, agent_of) : std::nullopt;
  if (!sum) return std::nullopt;
  const auto& [factor, terms] = *sum;
  std::map<std::pair<int, int>, ex> edge_terms;
  ex rest = 0;
  for (const ex& t : terms) {
    std::set<int> involved;
    agents_in(t, agent_of, involved);
    if (involved.size() == 2)
      edge_terms[{*involved.begin(), *involved.rbegin()}] += factor * t;
    else
      rest += factor * t;
  }
  std::vector<EdgeClass> loops;
  for (EdgeClass& c : edge_classes(edge_terms, *slots)) {
    if (c.edges.size() >= 2)
      loops.push_back(std::move(c));
    else
      rest += c.term;
  }
  if (loops.empty()) return std::nullopt;

  // The gradient's variables s_i; a variable must be read from q(i) for grad(i) to be its entry.
  std::map<ex, unsigned, GiNaC::ex_is_less> s_index;
  for (unsigned i = 0; i < out.s.size(); ++i) s_index[out.s[i]] = i;
  const bool derivatives = out.gradient || out.hessian;
  std::map<std::pair<unsigned, unsigned>, std::size_t> position;  // Hessian entry → stored index
  if (out.hessian)
    for (std::size_t k = 0; k < out.hessian_pattern->size(); ++k) position[(*out.hessian_pattern)[k]] = k;

  // Per class: the template's variables, ∂term/∂v, the nonzero ∂²term/∂v∂w and, per edge, where
  // each of them lands in the stored Hessian. Everything is summed as it will be emitted and
  // checked against the model's derivatives.
  std::vector<ex> gradient(out.s.size());
  std::map<std::pair<unsigned, unsigned>, ex> hessian;
  for (unsigned i = 0; i < out.s.size() && derivatives; ++i) {
    gradient[i] = rest.diff(GiNaC::ex_to<GiNaC::symbol>(out.s[i]));
    if (out.hessian)
      for (unsigned j = 0; j < out.s.size(); ++j)
        if (gradient[i].has(out.s[j])) hessian[{i, j}] = gradient[i].diff(GiNaC::ex_to<GiNaC::symbol>(out.s[j]));
  }
  std::vector<std::vector<EdgeVariable>> variables(loops.size());
  std::vector<std::vector<ex>> first_derivative(loops.size());
  std::vector<std::vector<std::tuple<std::size_t, std::size_t, ex>>> second_derivative(loops.size());
  std::vector<std::vector<std::vector<std::size_t>>> hessian_at(loops.size());  // [class][edge][pair]
  for (std::size_t c = 0; c < loops.size() && derivatives; ++c) {
    const EdgeClass& k = loops[c];
    for (const int agent : {k.a0, k.b0})
      for (const auto& [key, items] : slots->of[static_cast<std::size_t>(agent)])
        for (std::size_t j = 0; j < items.size(); ++j) {
          const ex& symbol = items[j].second;
          const auto it = s_index.find(symbol);
          if (it == s_index.end()) continue;
          if (key != ArrayKey{"q", '('}) return std::nullopt;
          for (int other = 0; other < agents; ++other) {  // every agent's entry of the slot is its s_i = q(i)
            const auto at = s_index.find(slots->symbol(other, {key, j}));
            if (at == s_index.end() ||
                slots->of[static_cast<std::size_t>(other)].at(key)[j].first[0] != static_cast<long>(at->second))
              return std::nullopt;
          }
          variables[c].push_back({{key, j}, agent == k.b0, symbol});
        }
    for (const auto& v : variables[c])
      first_derivative[c].push_back(k.term.diff(GiNaC::ex_to<GiNaC::symbol>(v.symbol)));
    for (std::size_t p = 0; p < variables[c].size() && out.hessian; ++p)
      for (std::size_t q = 0; q < variables[c].size(); ++q) {
        const ex second = first_derivative[c][p].diff(GiNaC::ex_to<GiNaC::symbol>(variables[c][q].symbol));
        if (!second.is_zero()) second_derivative[c].emplace_back(p, q, second);
      }
    for (const auto& edge : k.edges) {
      const int a = edge.first, b = edge.second;  // not a structured binding: the lambda captures them
      const GiNaC::exmap to = slots->rename(k.a0, k.b0, a, b);
      auto index_of = [&](const EdgeVariable& v) { return s_index.at(slots->symbol(v.of_b ? b : a, v.slot)); };
      for (std::size_t p = 0; p < variables[c].size(); ++p)
        gradient[index_of(variables[c][p])] += first_derivative[c][p].subs(to);
      std::vector<std::size_t> at;
      for (const auto& [p, q, second] : second_derivative[c]) {
        const std::pair<unsigned, unsigned> entry{index_of(variables[c][p]), index_of(variables[c][q])};
        const auto found = position.find(entry);
        if (found == position.end()) return std::nullopt;  // an entry the pattern does not store
        at.push_back(found->second);
        hessian[entry] += second.subs(to);
      }
      hessian_at[c].push_back(at);
    }
  }
  if (out.gradient)
    for (unsigned i = 0; i < out.s.size(); ++i)
      if (!equal_exactly(gradient[i], (*out.gradient)(i, 0))) return std::nullopt;
  if (out.hessian) {
    for (const auto& [entry, value] : hessian)
      if (!position.count(entry) && !value.is_zero() && !equal_exactly(value, 0)) return std::nullopt;
    for (const auto& [i, j] : *out.hessian_pattern) {
      const auto it = hessian.find({i, j});
      if (!equal_exactly(it == hessian.end() ? ex(0) : it->second, (*out.hessian)(i, j))) return std::nullopt;
    }
  }

  const std::string& in = base.indent;
  std::string code =
      in + "// ϕs over the formation's edges: each class of edges (one edge's terms with its robots' names\n" + in +
      "// replaced, proved at generation) is a loop over its table of robots (a, b), in which the first\n" + in +
      "// edge's names stand for edge (a, b)'s; the other terms are written out.\n";
  if (out.value) code += in + "double phi = 0;\n";
  if (out.gradient) code += in + "grad.setZero();\n";
  if (out.hessian) code += in + "hess.values.fill(0.0);\n";
  {
    FunctionBody body = base;
    body.outputs.clear();
    body.zero_first.clear();
    body.accumulate = true;
    body.temporary_prefix = "e";
    body.indent = in + "  ";
    if (out.value && !rest.is_zero()) body.outputs.push_back({"phi", rest});
    if (out.gradient)
      for (unsigned i = 0; i < out.s.size(); ++i) {
        const ex d = rest.diff(GiNaC::ex_to<GiNaC::symbol>(out.s[i]));
        if (!d.is_zero()) body.outputs.push_back({fmt::format("grad({})", i), d});
      }
    if (out.hessian)
      for (std::size_t k = 0; k < out.hessian_pattern->size(); ++k) {
        const auto [i, j] = (*out.hessian_pattern)[k];
        const ex d = rest.diff(GiNaC::ex_to<GiNaC::symbol>(out.s[i])).diff(GiNaC::ex_to<GiNaC::symbol>(out.s[j]));
        if (!d.is_zero()) body.outputs.push_back({fmt::format("hess.values[{}]", k), d});
      }
    if (!body.outputs.empty()) code += in + "{\n" + body.render() + in + "}\n";
  }
  for (std::size_t c = 0; c < loops.size(); ++c) {
    const EdgeClass& k = loops[c];
    std::vector<std::string> pairs;
    for (const auto& [a, b] : k.edges) pairs.push_back(fmt::format("{{{}, {}}}", a, b));
    code += in + fmt::format("static constexpr std::array<std::array<int, 2>, {}> edges{} = {{{{{}}}}};\n",
                             k.edges.size(), c, fmt::join(pairs, ", "));
    if (out.hessian && !second_derivative[c].empty()) {
      std::vector<std::string> rows;
      for (const auto& at : hessian_at[c]) rows.push_back(fmt::format("{{{}}}", fmt::join(at, ", ")));
      code += in + fmt::format("static constexpr std::array<std::array<int, {}>, {}> hess_at{} = {{{{{}}}}};\n",
                               second_derivative[c].size(), k.edges.size(), c, fmt::join(rows, ", "));
    }
    FunctionBody loop = base;
    loop.outputs.clear();
    loop.zero_first.clear();
    loop.accumulate = true;
    loop.temporary_prefix = fmt::format("k{}t", c);
    loop.loop = fmt::format("for (std::size_t e = 0; e < {}; ++e)", k.edges.size());
    loop.loop_prologue = in + fmt::format("  const int a = edges{0}[e][0], b = edges{0}[e][1];\n", c);
    auto role = [&](const ex& symbol) -> std::optional<std::pair<Slot, std::string>> {
      const auto it = slots->where.find(symbol);
      if (it == slots->where.end()) return std::nullopt;
      if (it->second.first == k.a0) return std::pair{it->second.second, std::string("a")};
      if (it->second.first == k.b0) return std::pair{it->second.second, std::string("b")};
      return std::pair{it->second.second, std::string()};
    };
    loop.inputs.clear();
    for (const auto& input : base.inputs) {
      const auto r = role(input.symbol);
      if (!r)
        loop.inputs.push_back(input);  // shared by every edge
      else if (!r->second.empty())
        loop.inputs.push_back({input.symbol, input.local, slots->at(r->first, r->second)});
    }
    for (auto& [symbol, name] : loop.fixed_names) {
      const auto r = role(symbol);
      if (!r || r->second.empty()) continue;
      name = slots->at(r->first, r->second);
      loop.loop_variant.push_back(symbol);
    }
    if (out.value) loop.outputs.push_back({"phi", k.term});
    if (out.gradient)
      for (std::size_t p = 0; p < variables[c].size(); ++p) {
        const EdgeVariable& v = variables[c][p];
        loop.outputs.push_back({at_variable("grad", '(', slots->first.at(v.slot.first)[v.slot.second],
                                            slots->stride.at(v.slot.first)[v.slot.second], v.of_b ? "b" : "a"),
                                first_derivative[c][p]});
      }
    if (out.hessian)
      for (std::size_t p = 0; p < second_derivative[c].size(); ++p)
        loop.outputs.push_back(
            {fmt::format("hess.values[hess_at{}[e][{}]]", c, p), std::get<2>(second_derivative[c][p])});
    code += loop.render();
  }
  if (out.value) code += in + "return phi;\n";
  return code;
}

}  // namespace pcdgen
