#include "analysis/rank_certificate.hpp"

#include <fmt/format.h>

#include <sstream>

#include "analysis/witness.hpp"
#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::numeric;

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
  PointSymbols symbols;  // the point construction is shared with the claims' witnesses (analysis/witness)
  for (std::size_t j = 0; j < cols.size(); ++j)
    for (const auto& e : cols[j]) {
      expanded[j].push_back(expand_trig(e));
      symbols.collect(expanded[j].back());
    }
  if (symbols.compound) {
    out.reason = "a sine or cosine of a compound argument remains after expansion";
    return out;
  }
  for (const auto& a : symbols.angles)
    if (symbols.plain.count(a)) {
      out.reason = fmt::format("'{}' appears both inside and outside sin/cos", to_text(a));
      return out;
    }
  const GiNaC::exmap parameters = rational_parameters(model);
  for (int attempt = 0; attempt < kRationalPointAttempts; ++attempt) {
    const RationalPoint rp = rational_point(model, symbols, parameters, attempt, false);
    GiNaC::exmap point = rp.trig;  // no angle is plain (checked above), so one substitution does
    point.insert(rp.plain.begin(), rp.plain.end());
    const std::string& described = rp.described;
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
    out.minor = to_text(minor.determinant());
    out.point = described.empty() ? "any (the vectors are constant)" : described;
    return out;
  }
  out.reason = "every rational point tried lies where the rank drops";
  return out;
}

}  // namespace pcdgen
