#include "analysis/singular_script.hpp"

#include <fmt/format.h>

#include <sstream>

#include "io/text.hpp"
#include "symbolic/canonical_order.hpp"

namespace pcdgen::zero_set_detail {
namespace {

// Singular reorders a polynomial's terms itself; the canonical text keeps the script (and so
// Singular's run) the same from one pcdgen run to the next.
std::string poly_text(const GiNaC::ex& e) { return canonical_text(e, TextStyle::math); }

}  // namespace

static std::string ring_for(const Prepared& p, int k) {
  std::string vars;
  for (const auto& v : p.variables) vars += (vars.empty() ? "" : ", ") + v.symbol.get_name();
  return fmt::format("ring R{0} = 0, ({1}), dp;\nshort = 0;\n", k, vars);
}

// Prints the minimal associated primes of I<k>, each with its dimension, reduced Gröbner basis,
// the normal form of every variable (constant when the component fixes it) and, for points, the
// univariate eliminant of every variable. Output lines are tagged with @@.
static std::string components_of(const Prepared& p, int k) {
  std::string s = fmt::format("ideal G{0} = std(I{0});\nprint(\"@@P {0}\");\n", k);
  s += fmt::format("if (dim(G{0}) >= 0) {{\n  list L{0} = minAssGTZ(I{0});\n  ideal P{0}; int i{0}; poly e{0};\n", k);
  s += fmt::format("  for (i{0} = 1; i{0} <= size(L{0}); i{0}++) {{\n    P{0} = std(L{0}[i{0}]);\n", k);
  s += fmt::format("    print(\"@@C \" + string(dim(P{0})));\n", k);
  s += fmt::format(
      "    int j{0}; for (j{0} = 1; j{0} <= size(P{0}); j{0}++) {{ print(\"@@G \" + string(P{0}[j{0}])); }}\n", k);
  for (std::size_t t = 0; t < p.variables.size(); ++t) {
    const std::string v = p.variables[t].symbol.get_name();
    std::string others = "1";
    for (std::size_t u = 0; u < p.variables.size(); ++u)
      if (u != t) others += "*" + p.variables[u].symbol.get_name();
    s += fmt::format("    print(\"@@V {1} \" + string(reduce({2}, P{0})));\n", k, t, v);
    s += fmt::format(
        "    if (dim(P{0}) == 0) {{ e{0} = std(eliminate(P{0}, {2}))[1]; print(\"@@E {1} \" + string(e{0})); }}\n", k,
        t, others);
  }
  s += fmt::format("    kill j{0};\n  }}\n}}\nprint(\"@@D {0}\");\n", k);
  return s;
}

// The Singular commands for one problem: the ideal of all maximal minors and S² + C² − 1.
std::string script_for(const Prepared& p, int k) {
  std::string entries;
  for (unsigned i = 0; i < p.dimension; ++i)
    for (const auto& c : p.columns) entries += (entries.empty() ? "" : ", ") + poly_text(c[i]);
  std::string relations;
  for (const auto& r : p.ring->circle_relations()) relations += ", " + poly_text(r);
  std::string s = ring_for(p, k);
  s += fmt::format("matrix A{0}[{1}][{2}] = {3};\n", k, p.dimension, p.columns.size(), entries);
  s += fmt::format("ideal I{0} = minor(A{0}, {1}){2};\n", k, p.dimension, relations);
  if (!p.exclude.empty()) {
    std::string excluded;
    for (unsigned i = 0; i < p.exclude_dimension; ++i)
      for (const auto& c : p.exclude) excluded += (excluded.empty() ? "" : ", ") + poly_text(c[i]);
    s += fmt::format("matrix B{0}[{1}][{2}] = {3};\nI{0} = sat(I{0}, minor(B{0}, {1}))[1];\n", k, p.exclude_dimension,
                     p.exclude.size(), excluded);
  }
  return s + components_of(p, k);
}

// A component whose real points are fewer than its complex dimension says (r1² + r2² = 0 is a
// complex curve pair with one real point): its real radical, decomposed again (realrad.lib).
std::string real_radical_script(const Prepared& p, int k, const std::vector<std::string>& generators) {
  return ring_for(p, k) + fmt::format("ideal I{0} = realrad(ideal({1}));\n", k, joined(generators)) +
         components_of(p, k);
}

std::string primes_script(const Prepared& p, int k, const std::vector<GiNaC::ex>& generators) {
  std::vector<std::string> texts;
  for (const auto& g : generators) texts.push_back(poly_text(g));
  return ring_for(p, k) + fmt::format("ideal I{0} = ideal({1});\n", k, joined(texts)) + components_of(p, k);
}

std::map<int, RawResult> parse_output(const std::string& out) {
  std::map<int, RawResult> results;
  RawResult* current = nullptr;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("@@", 0) != 0) continue;
    const char tag = line.size() > 2 ? line[2] : ' ';
    const std::string rest = line.size() > 4 ? line.substr(4) : "";
    if (tag == 'P') {
      current = &results[std::stoi(rest)];
    } else if (!current) {
      continue;
    } else if (tag == 'C') {
      current->components.push_back({std::stoi(rest), {}, {}, {}});
    } else if (tag == 'G' && !current->components.empty()) {
      current->components.back().generators.push_back(rest);
    } else if ((tag == 'V' || tag == 'E') && !current->components.empty()) {
      const auto space = rest.find(' ');
      const std::size_t t = std::stoul(rest.substr(0, space));
      auto& target = tag == 'V' ? current->components.back().values : current->components.back().eliminants;
      target[t] = rest.substr(space + 1);
    } else if (tag == 'D') {
      current->done = true;
      current = nullptr;
    }
  }
  return results;
}

}  // namespace pcdgen::zero_set_detail
