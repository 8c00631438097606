#include "symbolic/linear_algebra.hpp"

#include "symbolic/canonical_order.hpp"
#include "symbolic/simplify.hpp"

#include <algorithm>

namespace pcdgen {
using GiNaC::ex;
using GiNaC::matrix;

RowReduction row_reduce(const matrix& a, const std::vector<unsigned>& column_order) {
  const unsigned rows = a.rows(), cols = a.cols();
  std::vector<unsigned> order = column_order;
  for (unsigned c = 0; c < cols; ++c)
    if (std::find(order.begin(), order.end(), c) == order.end()) order.push_back(c);
  matrix m = a;
  std::vector<unsigned> origin(rows);
  for (unsigned i = 0; i < rows; ++i) origin[i] = i;
  RowReduction out;
  unsigned rank = 0;
  for (unsigned c : order) {
    if (rank >= rows) break;
    int best = -1;
    std::size_t best_size = 0;
    for (unsigned i = rank; i < rows; ++i) {
      if (is_zero_exactly(m(i, c))) continue;
      const std::size_t size = expression_size(m(i, c));
      if (best < 0 || size < best_size) best = static_cast<int>(i), best_size = size;
    }
    if (best < 0) continue;
    if (static_cast<unsigned>(best) != rank) {
      for (unsigned j = 0; j < cols; ++j) std::swap(m(rank, j), m(best, j));
      std::swap(origin[rank], origin[best]);
    }
    const ex pivot = m(rank, c);
    for (unsigned j = 0; j < cols; ++j) m(rank, j) = simplify(m(rank, j) / pivot);
    for (unsigned i = 0; i < rows; ++i) {
      if (i == rank || is_zero_exactly(m(i, c))) continue;
      const ex factor = m(i, c);
      for (unsigned j = 0; j < cols; ++j) m(i, j) = simplify(m(i, j) - factor * m(rank, j));
    }
    out.pivot_columns.push_back(c);
    ++rank;
  }
  for (unsigned i = rank; i < rows; ++i) out.dependent_rows.push_back(origin[i]);
  out.reduced = m;
  return out;
}

namespace {

// The numeric coefficient of the first term, in canonical order, of an expanded expression (for a
// sign convention that does not depend on GiNaC's hash order).
GiNaC::numeric leading_coefficient(const ex& e) {
  ex term = e.expand();
  if (GiNaC::is_a<GiNaC::add>(term)) term = canonical_operands(term).front();
  if (GiNaC::is_a<GiNaC::numeric>(term)) return GiNaC::ex_to<GiNaC::numeric>(term);
  if (GiNaC::is_a<GiNaC::mul>(term)) {
    const ex last = term.op(term.nops() - 1);
    if (GiNaC::is_a<GiNaC::numeric>(last)) return GiNaC::ex_to<GiNaC::numeric>(last);
  }
  return 1;
}

}  // namespace

namespace {

matrix basis_from(const matrix& a, const RowReduction& rr);

}  // namespace

matrix null_space(const matrix& a) { return basis_from(a, row_reduce(a)); }

matrix null_space_with_pivots(const matrix& a, const std::vector<unsigned>& pivots) {
  const RowReduction rr = row_reduce(a, pivots);
  if (rr.pivot_columns.size() != pivots.size() || !std::equal(pivots.begin(), pivots.end(), rr.pivot_columns.begin()))
    return matrix(0, 0);
  return basis_from(a, rr);
}

namespace {

matrix basis_from(const matrix& a, const RowReduction& rr) {
  const unsigned cols = a.cols();
  std::vector<bool> is_pivot(cols, false);
  for (unsigned c : rr.pivot_columns) is_pivot[c] = true;
  const unsigned dim = cols - static_cast<unsigned>(rr.pivot_columns.size());
  matrix basis(cols, dim);
  unsigned k = 0;
  for (unsigned f = 0; f < cols; ++f) {
    if (is_pivot[f]) continue;
    std::vector<ex> v(cols, 0);
    v[f] = 1;
    for (unsigned i = 0; i < rr.pivot_columns.size(); ++i) v[rr.pivot_columns[i]] = -rr.reduced(i, f);
    // Clear denominators, then common factors, so the basis is as simple as the paper's. GiNaC's
    // gcd/lcm need polynomials, so functions (sin θ, sqrt ...) become temporary symbols here.
    GiNaC::exmap atoms;
    for (auto& e : v) e = GiNaC::normal(e.to_rational(atoms));
    ex denominators = 1;
    for (const auto& e : v) denominators = GiNaC::lcm(denominators, e.denom());
    ex common = 0;
    for (auto& e : v) {
      e = GiNaC::normal(e * denominators);
      if (!e.is_zero()) common = common.is_zero() ? e.numer() : GiNaC::gcd(common, e.numer());
    }
    if (!common.is_zero() && !GiNaC::is_a<GiNaC::numeric>(common))
      for (auto& e : v) e = GiNaC::normal(e / common);
    for (auto& e : v) e = e.subs(atoms);
    ex sign = 1;
    for (const auto& e : v)
      if (!e.is_zero()) {
        if (leading_coefficient(e) < 0) sign = -1;
        break;
      }
    for (unsigned i = 0; i < cols; ++i) basis(i, k) = simplify(sign * v[i]);
    ++k;
  }
  return basis;
}

}  // namespace

matrix simplify_matrix(const matrix& m) {
  matrix out(m.rows(), m.cols());
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j) out(i, j) = simplify(m(i, j));
  return out;
}

bool is_zero_matrix(const matrix& m) {
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j)
      if (!is_zero_exactly(m(i, j))) return false;
  return true;
}

matrix time_derivative(const matrix& m, const std::vector<ex>& coords, const std::vector<ex>& rates) {
  matrix out(m.rows(), m.cols());
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j) {
      const ex& e = m(i, j);
      if (e.is_zero()) continue;
      ex d = 0;
      for (std::size_t k = 0; k < coords.size(); ++k)
        if (e.has(coords[k])) d += e.diff(GiNaC::ex_to<GiNaC::symbol>(coords[k])) * rates[k];
      out(i, j) = d;
    }
  return out;
}

matrix transpose(const matrix& m) { return m.transpose(); }

matrix block(const matrix& m, unsigned row0, unsigned col0, unsigned rows, unsigned cols) {
  matrix out(rows, cols);
  for (unsigned i = 0; i < rows; ++i)
    for (unsigned j = 0; j < cols; ++j) out(i, j) = m(row0 + i, col0 + j);
  return out;
}

}  // namespace pcdgen
