#include "emit/edge_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "emit/agent_slots.hpp"
#include "emit/indexed.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using Entry = std::pair<unsigned, unsigned>;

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

// A variable of the gradient in a class's template edge: its slot, and whether it is b0's.
struct EdgeVariable {
  Slot slot;
  bool of_b;
  ex symbol;
};

// A nonzero ∂²term/∂v_p∂v_q of the template edge.
struct SecondDerivative {
  std::size_t p, q;
  ex value;
};

// One edge's term and the edges (a, b) whose terms are it with (a0, b0)'s names replaced by
// theirs; once derived, the template's variables, its derivatives and, per edge, where each of
// them lands in s and in the stored Hessian.
struct EdgeClass {
  int a0, b0;
  ex term;
  std::vector<std::pair<int, int>> edges;
  std::vector<EdgeVariable> variables;
  std::vector<ex> first;                             // ∂term/∂v_p
  std::vector<SecondDerivative> second;              // the nonzero ∂²term/∂v_p∂v_q
  std::vector<std::vector<unsigned>> gradient_at;    // [edge][p]: v_p's index in s for that edge
  std::vector<std::vector<std::size_t>> hessian_at;  // [edge][k]: second[k]'s index in the stored values
};

// The terms of ϕs by class of like edges (two edges or more) and the rest, written unrolled.
struct EdgeSplit {
  std::vector<EdgeClass> loops;
  ex rest = 0;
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
    if (!placed) classes.push_back({pair.first, pair.second, term, {pair}, {}, {}, {}, {}, {}});
  }
  return classes;
}

// Classify: ϕs's terms of two agents by edge, the edges by class; nothing without a class of two.
std::optional<EdgeSplit> classify(const ex& phi, const AgentOf& agent_of, const AgentSlots& slots) {
  const auto sum = as_sum(phi, agent_of);
  if (!sum) return std::nullopt;
  const auto& [factor, terms] = *sum;
  std::map<std::pair<int, int>, ex> edge_terms;
  EdgeSplit split;
  for (const ex& t : terms) {
    std::set<int> involved;
    agents_in(t, agent_of, involved);
    if (involved.size() == 2)
      edge_terms[{*involved.begin(), *involved.rbegin()}] += factor * t;
    else
      split.rest += factor * t;
  }
  for (EdgeClass& c : edge_classes(edge_terms, slots)) {
    if (c.edges.size() >= 2)
      split.loops.push_back(std::move(c));
    else
      split.rest += c.term;
  }
  if (split.loops.empty()) return std::nullopt;
  return split;
}

// Where the gradient's and the Hessian's entries are: s_i's index and each stored (i, j)'s.
struct Layout {
  std::map<ex, unsigned, GiNaC::ex_is_less> s_index;
  std::map<Entry, std::size_t> position;
  explicit Layout(const EdgeOutputs& out) {
    for (unsigned i = 0; i < out.s.size(); ++i) s_index[out.s[i]] = i;
    if (out.hessian)
      for (std::size_t k = 0; k < out.hessian_pattern.size(); ++k) position[out.hessian_pattern[k]] = k;
  }
};

// Derive: the class's variables (a variable must be read from q(i) for grad(i) to be its entry,
// for every agent), ∂term/∂v, the nonzero ∂²term/∂v∂w and, per edge, where each lands; false
// when a variable is not so read or an edge writes a Hessian entry the pattern does not store.
bool derive(EdgeClass& k, const AgentSlots& slots, const EdgeOutputs& out, const Layout& layout, int agents) {
  for (const int agent : {k.a0, k.b0})
    for (const auto& [key, items] : slots.of[static_cast<std::size_t>(agent)])
      for (std::size_t j = 0; j < items.size(); ++j) {
        const ex& symbol = items[j].second;
        if (!layout.s_index.count(symbol)) continue;
        if (key != ArrayKey{"q", '('}) return false;
        for (int other = 0; other < agents; ++other) {  // every agent's entry of the slot is its s_i = q(i)
          const auto at = layout.s_index.find(slots.symbol(other, {key, j}));
          if (at == layout.s_index.end() ||
              slots.of[static_cast<std::size_t>(other)].at(key)[j].first[0] != static_cast<long>(at->second))
            return false;
        }
        k.variables.push_back({{key, j}, agent == k.b0, symbol});
      }
  for (const auto& v : k.variables) k.first.push_back(k.term.diff(GiNaC::ex_to<GiNaC::symbol>(v.symbol)));
  for (std::size_t p = 0; p < k.variables.size() && out.hessian; ++p)
    for (std::size_t q = 0; q < k.variables.size(); ++q) {
      const ex second = k.first[p].diff(GiNaC::ex_to<GiNaC::symbol>(k.variables[q].symbol));
      if (!second.is_zero()) k.second.push_back({p, q, second});
    }
  for (const auto& [a, b] : k.edges) {
    std::vector<unsigned> at_s;
    for (const auto& v : k.variables) at_s.push_back(layout.s_index.at(slots.symbol(v.of_b ? b : a, v.slot)));
    std::vector<std::size_t> at;
    for (const auto& d : k.second) {
      const auto found = layout.position.find({at_s[d.p], at_s[d.q]});
      if (found == layout.position.end()) return false;
      at.push_back(found->second);
    }
    k.gradient_at.push_back(std::move(at_s));
    k.hessian_at.push_back(std::move(at));
  }
  return true;
}

// Verify: the rest's derivatives plus every edge's, summed as they will be emitted, are exactly
// the model's ∂ϕs/∂s and ∂²ϕs/∂s², and nothing lands outside the stored pattern.
bool verify(const EdgeSplit& split, const AgentSlots& slots, const EdgeOutputs& out, const Layout& layout) {
  std::vector<ex> gradient(out.s.size());
  std::map<Entry, ex> hessian;
  for (unsigned i = 0; i < out.s.size(); ++i) {
    gradient[i] = split.rest.diff(GiNaC::ex_to<GiNaC::symbol>(out.s[i]));
    if (out.hessian)
      for (unsigned j = 0; j < out.s.size(); ++j)
        if (gradient[i].has(out.s[j])) hessian[{i, j}] = gradient[i].diff(GiNaC::ex_to<GiNaC::symbol>(out.s[j]));
  }
  for (const EdgeClass& k : split.loops)
    for (std::size_t e = 0; e < k.edges.size(); ++e) {
      const GiNaC::exmap to = slots.rename(k.a0, k.b0, k.edges[e].first, k.edges[e].second);
      for (std::size_t p = 0; p < k.variables.size(); ++p) gradient[k.gradient_at[e][p]] += k.first[p].subs(to);
      for (const auto& d : k.second) hessian[{k.gradient_at[e][d.p], k.gradient_at[e][d.q]}] += d.value.subs(to);
    }
  if (out.gradient)
    for (unsigned i = 0; i < out.s.size(); ++i)
      if (!equal_exactly(gradient[i], (*out.gradient)(i, 0))) return false;
  if (out.hessian) {
    for (const auto& [entry, value] : hessian)
      if (!layout.position.count(entry) && !value.is_zero() && !equal_exactly(value, 0)) return false;
    for (const auto& [i, j] : out.hessian_pattern) {
      const auto it = hessian.find({i, j});
      if (!equal_exactly(it == hessian.end() ? ex(0) : it->second, (*out.hessian)(i, j))) return false;
    }
  }
  return true;
}

// The terms of no class, unrolled, added into phi, grad and hess.
std::string render_rest(const FunctionBody& base, const ex& rest, const EdgeOutputs& out) {
  FunctionBody body = base;
  body.outputs.clear();
  body.zero_first.clear();
  body.accumulate = true;
  body.temporary_prefix = "e";
  body.indent = base.indent + "  ";
  if (out.value && !rest.is_zero()) body.outputs.push_back({whole("phi"), rest});
  if (out.gradient)
    for (unsigned i = 0; i < out.s.size(); ++i) {
      const ex d = rest.diff(GiNaC::ex_to<GiNaC::symbol>(out.s[i]));
      if (!d.is_zero()) body.outputs.push_back({entry("grad", {i}), d});
    }
  if (out.hessian)
    for (std::size_t k = 0; k < out.hessian_pattern.size(); ++k) {
      const auto [i, j] = out.hessian_pattern[k];
      const ex d = rest.diff(GiNaC::ex_to<GiNaC::symbol>(out.s[i])).diff(GiNaC::ex_to<GiNaC::symbol>(out.s[j]));
      if (!d.is_zero()) body.outputs.push_back({entry("hess.values", {static_cast<long>(k)}, '['), d});
    }
  if (body.outputs.empty()) return "";
  return base.indent + "{\n" + body.render() + base.indent + "}\n";
}

// One class as a loop over its table of edges (a, b), with the template edge's names standing
// for edge (a, b)'s and its derivatives scattered by the table hess_at<c>.
std::string render_class(const FunctionBody& base, const EdgeClass& k, std::size_t c, const AgentSlots& slots,
                         const EdgeOutputs& out) {
  const std::string& in = base.indent;
  std::vector<std::string> pairs;
  for (const auto& [a, b] : k.edges) pairs.push_back(fmt::format("{{{}, {}}}", a, b));
  std::string code = in + fmt::format("static constexpr std::array<std::array<int, 2>, {}> edges{} = {{{{{}}}}};\n",
                                      k.edges.size(), c, fmt::join(pairs, ", "));
  const std::string table = fmt::format("hess_at{}", c);
  if (out.hessian && !k.second.empty()) {
    std::vector<std::string> rows;
    for (const auto& at : k.hessian_at) rows.push_back(fmt::format("{{{}}}", fmt::join(at, ", ")));
    code += in + fmt::format("static constexpr std::array<std::array<int, {}>, {}> {} = {{{{{}}}}};\n", k.second.size(),
                             k.edges.size(), table, fmt::join(rows, ", "));
  }
  FunctionBody loop = base;
  loop.outputs.clear();
  loop.zero_first.clear();
  loop.accumulate = true;
  loop.temporary_prefix = fmt::format("k{}t", c);
  loop.loop = fmt::format("for (std::size_t e = 0; e < {}; ++e)", k.edges.size());
  loop.loop_prologue = in + fmt::format("  const int a = edges{0}[e][0], b = edges{0}[e][1];\n", c);
  // A symbol's slot and its robot in the loop: `a` (a0's), `b` (b0's) or none (another robot's).
  auto role = [&](const ex& symbol) -> std::optional<std::pair<Slot, std::string>> {
    const auto it = slots.where.find(symbol);
    if (it == slots.where.end()) return std::nullopt;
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
      loop.inputs.push_back({input.symbol, input.local, slots.at(r->first, r->second)});
  }
  for (auto& [symbol, name] : loop.fixed_names) {
    const auto r = role(symbol);
    if (!r || r->second.empty()) continue;
    name = slots.at(r->first, r->second);
    loop.loop_variant.push_back(symbol);
  }
  if (out.value) loop.outputs.push_back({whole("phi"), k.term});
  if (out.gradient)
    for (std::size_t p = 0; p < k.variables.size(); ++p) {
      const EdgeVariable& v = k.variables[p];
      loop.outputs.push_back({at_variable("grad", '(', slots.first.at(v.slot.first)[v.slot.second],
                                          slots.stride.at(v.slot.first)[v.slot.second], v.of_b ? "b" : "a"),
                              k.first[p]});
    }
  if (out.hessian)
    for (std::size_t p = 0; p < k.second.size(); ++p)
      loop.outputs.push_back(
          {Indexed{"hess.values", std::nullopt, '[', {IndexTerm{0, 1, "e", table, static_cast<long>(p)}}},
           k.second[p].value});
  return code + loop.render();
}

}  // namespace

std::optional<std::string> render_over_edges(const FunctionBody& base, const ex& phi, const EdgeOutputs& out,
                                             const AgentOf& agent_of, int agents) {
  if (agents < 2) return std::nullopt;
  const auto slots = agent_slots(base, agent_of, agents);
  if (!slots) return std::nullopt;
  auto split = classify(phi, agent_of, *slots);
  if (!split) return std::nullopt;
  const Layout layout(out);
  if (out.gradient || out.hessian) {
    for (EdgeClass& k : split->loops)
      if (!derive(k, *slots, out, layout, agents)) return std::nullopt;
    if (!verify(*split, *slots, out, layout)) return std::nullopt;
  }

  const std::string& in = base.indent;
  std::string code =
      in + "// ϕs over the formation's edges: each class of edges (one edge's terms with its robots' names\n" + in +
      "// replaced, proved at generation) is a loop over its table of robots (a, b), in which the first\n" + in +
      "// edge's names stand for edge (a, b)'s; the other terms are written out.\n";
  if (out.value) code += in + "double phi = 0;\n";
  if (out.gradient) code += in + "grad.setZero();\n";
  if (out.hessian) code += in + "hess.values.fill(0.0);\n";
  code += render_rest(base, split->rest, out);
  for (std::size_t c = 0; c < split->loops.size(); ++c) code += render_class(base, split->loops[c], c, *slots, out);
  if (out.value) code += in + "return phi;\n";
  return code;
}

}  // namespace pcdgen
