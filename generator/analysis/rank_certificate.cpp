#include "analysis/rank_certificate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>
#include <sstream>

#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::numeric;

std::string text(const ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

numeric rational_near(double v) {
  return numeric(static_cast<long>(std::llround(v * 1024))) / 1024;  // exact, within 5e-4 of v
}

// Symbols that appear as the argument of sin or cos, and whether any appears elsewhere too.
void trig_arguments(const ex& e, std::set<ex, GiNaC::ex_is_less>& angles, bool& compound) {
  if (GiNaC::is_a<GiNaC::function>(e)) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    if (name == "sin" || name == "cos") {
      if (GiNaC::is_a<GiNaC::symbol>(e.op(0)))
        angles.insert(e.op(0));
      else
        compound = true;
      return;
    }
  }
  for (std::size_t i = 0; i < e.nops(); ++i) trig_arguments(e.op(i), angles, compound);
}

// The symbols of e outside sin/cos arguments.
void plain_symbols(const ex& e, std::set<ex, GiNaC::ex_is_less>& out) {
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    out.insert(e);
    return;
  }
  if (GiNaC::is_a<GiNaC::function>(e)) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    if (name == "sin" || name == "cos") return;
  }
  for (std::size_t i = 0; i < e.nops(); ++i) plain_symbols(e.op(i), out);
}

// Exact Gauss elimination: the pivot (row, column) pairs of a rational matrix.
std::vector<std::pair<unsigned, unsigned>> pivots(std::vector<std::vector<numeric>> a) {
  std::vector<std::pair<unsigned, unsigned>> out;
  const std::size_t rows = a.size(), cols = rows ? a[0].size() : 0;
  std::vector<unsigned> row_of(rows);
  for (unsigned i = 0; i < rows; ++i) row_of[i] = i;
  std::size_t r = 0;
  for (unsigned c = 0; c < cols && r < rows; ++c) {
    std::size_t p = r;
    while (p < rows && a[p][c].is_zero()) ++p;
    if (p == rows) continue;
    std::swap(a[p], a[r]);
    std::swap(row_of[p], row_of[r]);
    for (std::size_t i = r + 1; i < rows; ++i) {
      if (a[i][c].is_zero()) continue;
      const numeric f = a[i][c] / a[r][c];
      for (std::size_t j = c; j < cols; ++j) a[i][j] -= f * a[r][j];
    }
    out.emplace_back(row_of[r], c);
    ++r;
  }
  return out;
}

}  // namespace

RankCertificate certify_rank(const Model& model, const std::vector<std::vector<ex>>& cols, unsigned dimension,
                             unsigned claimed) {
  RankCertificate out;
  out.claimed = claimed;
  if (claimed == 0) {
    out.found = true;
    return out;
  }
  std::vector<std::vector<ex>> expanded(cols.size());
  std::set<ex, GiNaC::ex_is_less> angles, plain;
  bool compound = false;
  for (std::size_t j = 0; j < cols.size(); ++j)
    for (const auto& e : cols[j]) {
      expanded[j].push_back(expand_trig(e));
      trig_arguments(expanded[j].back(), angles, compound);
      plain_symbols(expanded[j].back(), plain);
    }
  if (compound) {
    out.reason = "a sine or cosine of a compound argument remains after expansion";
    return out;
  }
  for (const auto& a : angles)
    if (plain.count(a)) {
      out.reason = fmt::format("'{}' appears both inside and outside sin/cos", text(a));
      return out;
    }
  GiNaC::exmap parameters;
  for (const auto& [symbol, value] : model.parameter_values())
    if (GiNaC::is_a<GiNaC::numeric>(value))
      parameters[symbol] = rational_near(GiNaC::ex_to<numeric>(value).to_double());
  static const int u_num[] = {1, 2, 3, 5, 7, 4}, u_den[] = {2, 3, 4, 7, 9, 11};
  for (int attempt = 0; attempt < 6; ++attempt) {
    GiNaC::exmap point;
    std::string described;
    int k = attempt;
    for (const auto& a : angles) {  // a rational point on the unit circle, different per angle
      const numeric u = numeric(u_num[k % 6], u_den[(k + 1) % 6]);
      const numeric c = (1 - u * u) / (1 + u * u), s = 2 * u / (1 + u * u);
      point[GiNaC::cos(a)] = c;
      point[GiNaC::sin(a)] = s;
      if (described.size() < 200)
        described +=
            fmt::format("{}{}: (cos, sin) = ({}, {})", described.empty() ? "" : "; ", text(a), text(c), text(s));
      ++k;
    }
    for (const auto& x : plain) {
      if (parameters.count(x)) continue;
      numeric v = numeric(u_num[k % 6] + 1, u_den[k % 6]);  // a shape coordinate: inside its bounds if it has them
      for (unsigned i = 0; i < model.nr(); ++i)
        if (x.is_equal(model.r[i].symbol) && model.r_bounded[i]) {
          const auto [lo, hi] = model.r_bounds[i];
          v = rational_near(lo + (hi - lo) * (attempt + 1) / 8.0);
        }
      point[x] = v;
      if (described.size() < 200)
        described += fmt::format("{}{} = {}", described.empty() ? "" : "; ", text(x), text(v));
      ++k;
    }
    std::vector<std::vector<numeric>> a(dimension, std::vector<numeric>(cols.size()));
    bool rational = true;
    for (std::size_t j = 0; j < cols.size() && rational; ++j)
      for (unsigned i = 0; i < dimension && rational; ++i) {
        const ex v = GiNaC::normal(expanded[j][i].subs(point, GiNaC::subs_options::no_pattern).subs(parameters));
        rational = GiNaC::is_a<numeric>(v) && GiNaC::ex_to<numeric>(v).is_rational();
        if (rational) a[i][j] = GiNaC::ex_to<numeric>(v);
      }
    if (!rational) {
      out.reason = "an entry is not rational at a rational point (sqrt, exp or log of a coordinate)";
      return out;
    }
    const auto p = pivots(a);
    if (p.size() < claimed) continue;  // this point lies on the singular set: try another
    out.found = true;
    out.rank = static_cast<unsigned>(p.size());
    GiNaC::matrix minor(claimed, claimed);
    for (unsigned i = 0; i < claimed; ++i) {
      out.rows.push_back(p[i].first);
      out.vectors.push_back(p[i].second);
    }
    for (unsigned i = 0; i < claimed; ++i)
      for (unsigned j = 0; j < claimed; ++j) minor(i, j) = a[out.rows[i]][out.vectors[j]];
    out.minor = text(minor.determinant());
    out.point = described.empty() ? "any (the vectors are constant)" : described;
    return out;
  }
  out.reason = "every rational point tried lies where the rank drops";
  return out;
}

}  // namespace pcdgen
