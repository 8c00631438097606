#include "analysis/null_space_basis.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "analysis/trig_polynomial.hpp"
#include "symbolic/linear_algebra.hpp"
#include "symbolic/real_algebra.hpp"
#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;

// Calls f(subset) for each k-subset of {0..n-1} in lexicographic order, at most `limit` times.
template <class F>
void for_each_subset(unsigned n, unsigned k, unsigned limit, F f) {
  if (k > n) return;
  std::vector<unsigned> pick(k);
  for (unsigned i = 0; i < k; ++i) pick[i] = i;
  for (unsigned count = 0; count < limit; ++count) {
    if (!f(pick)) return;
    int j = static_cast<int>(k) - 1;
    while (j >= 0 && pick[j] == n - k + static_cast<unsigned>(j)) --j;
    if (j < 0) return;
    ++pick[j];
    for (unsigned i = static_cast<unsigned>(j) + 1; i < k; ++i) pick[i] = pick[i - 1] + 1;
  }
}

bool depends_on_shape(const ex& e, const Model& model, const Block& block) {
  return std::any_of(block.r.begin(), block.r.end(), [&](unsigned i) { return e.has(model.r[i].symbol); });
}

// Free of r and nonzero at the spec's parameter values.
bool nonzero_constant(const ex& e, const Model& model, const Block& block) {
  if (depends_on_shape(e, model, block)) return false;
  const ex value = canonical_evalf(e, model.parameter_values());
  return GiNaC::is_a<GiNaC::numeric>(value) && !value.is_zero();
}

// Interval arithmetic over the bounds (angles: sin, cos in [-1, 1]) keeps e off zero; with
// `everywhere`, over all of ℝ for every plain coordinate (12u² + 8 is [8, ∞) there).
bool nonzero_on_box(const ex& e, const Model& model, const Block& block, bool everywhere) {
  TrigRing ring(model, block.r);
  std::string why;
  const auto f = ring.to_ring(e, why);
  if (!f) return false;
  std::map<ex, Interval, GiNaC::ex_is_less> box;
  for (const auto& v : ring.variables()) {
    const double inf = std::numeric_limits<double>::infinity();
    if (v.kind != RingVariable::Kind::plain)
      box[v.symbol] = {-1, 1};
    else
      box[v.symbol] = v.bounded && !everywhere ? Interval{v.lower, v.upper} : Interval{-inf, inf};
  }
  try {
    // A denominator that could vanish makes the value unbounded: only accept a sign-definite one.
    return !interval_of(f->numerator, box).contains_zero() && !interval_of(f->denominator, box).contains_zero();
  } catch (const std::invalid_argument&) {
    return false;
  }
}

struct BasisJudgement {
  BasisValidity validity = BasisValidity::not_proved;
  std::string reason;
};

BasisJudgement judge(const matrix& Ds, const Model& model, const Block& block) {
  const unsigned rows = Ds.rows(), k = Ds.cols();
  std::vector<std::string> names;
  for (unsigned i : block.s) names.push_back(model.s[i].name);
  std::vector<std::pair<std::vector<unsigned>, ex>> minors;
  for_each_subset(rows, k, 200, [&](const std::vector<unsigned>& pick) {
    matrix m(k, k);
    for (unsigned i = 0; i < k; ++i)
      for (unsigned j = 0; j < k; ++j) m(i, j) = Ds(pick[i], j);
    minors.emplace_back(pick, simplify(m.determinant()));
    return true;
  });
  auto rows_text = [&](const std::vector<unsigned>& pick) {
    std::string out;
    for (unsigned i : pick) out += (out.empty() ? "" : ", ") + names[i];
    return out;
  };
  for (const auto& [pick, minor] : minors)
    if (nonzero_constant(minor, model, block))
      return {BasisValidity::everywhere, fmt::format("the minor on rows ({}) is {}", rows_text(pick), to_text(minor))};
  ex squares = 0;
  for (const auto& [pick, minor] : minors) squares += GiNaC::pow(minor, 2);
  squares = simplify(squares);
  if (nonzero_constant(squares, model, block))
    return {BasisValidity::everywhere, fmt::format("the squares of its maximal minors add up to {}", to_text(squares))};
  for (const bool everywhere : {true, false}) {
    const BasisValidity validity = everywhere ? BasisValidity::everywhere : BasisValidity::on_bounds;
    const char* where = everywhere ? "for every value of the shape coordinates" : "on the bounds";
    for (const auto& [pick, minor] : minors)
      if (nonzero_on_box(minor, model, block, everywhere))
        return {validity,
                fmt::format("the minor on rows ({}) keeps its sign {} (interval arithmetic)", rows_text(pick), where)};
    if (nonzero_on_box(squares, model, block, everywhere))
      return {validity, fmt::format("the sum of squares of its maximal minors, {}, stays positive {} (interval "
                                    "arithmetic)",
                                    to_text(squares), where)};
  }
  return {};
}

// The column with its denominators cleared (A·c = 0 is kept: the factor is a common one).
matrix fraction_free(const matrix& Ds, unsigned j) {
  ex common = 1;
  for (unsigned i = 0; i < Ds.rows(); ++i) common = GiNaC::lcm(common, GiNaC::denom(GiNaC::normal(Ds(i, j))));
  matrix c(Ds.rows(), 1);
  for (unsigned i = 0; i < Ds.rows(); ++i) c(i, 0) = GiNaC::expand(GiNaC::normal(Ds(i, j) * common));
  return c;
}

bool same_up_to_sign(const matrix& a, const matrix& b) {
  bool plus = true, minus = true;
  for (unsigned i = 0; i < a.rows() && (plus || minus); ++i) {
    plus = plus && (a(i, 0) - b(i, 0)).expand().is_zero();
    minus = minus && (a(i, 0) + b(i, 0)).expand().is_zero();
  }
  return plus || minus;
}

// Every pivot basis can degenerate inside the bounds while a basis valid everywhere exists: for
// u·dx + (u−1)·dy + (u+1)·dz each elimination divides by one coefficient, but (0, u+1, 1−u) and
// (−2, −u, u), a column of one pivot basis and the difference of two others, span the null space
// for every u. Candidates: k of the distinct fraction-free pivot-basis columns and their sums and
// differences, judged as the pivot bases are; at most `limit` candidates.
BasisChoice combined_basis(const std::vector<matrix>& pivot_bases, const Model& model, const Block& block,
                           unsigned limit) {
  std::vector<matrix> columns;
  auto add = [&](const matrix& c) {
    bool zero = true;
    for (unsigned i = 0; i < c.rows() && zero; ++i) zero = c(i, 0).is_zero();
    if (zero) return;
    for (const matrix& known : columns)
      if (same_up_to_sign(known, c)) return;
    columns.push_back(c);
  };
  for (const matrix& Ds : pivot_bases)
    for (unsigned j = 0; j < Ds.cols(); ++j) add(fraction_free(Ds, j));
  const std::size_t distinct = columns.size();
  for (std::size_t a = 0; a < distinct; ++a)
    for (std::size_t b = a + 1; b < distinct; ++b) {
      add(columns[a].add(columns[b]));
      add(columns[a].sub(columns[b]));
    }
  BasisChoice found;
  if (pivot_bases.empty()) return found;
  const unsigned k = pivot_bases.front().cols();
  for_each_subset(static_cast<unsigned>(columns.size()), k, limit, [&](const std::vector<unsigned>& pick) {
    if (pick.back() < distinct) return true;  // only pivot-basis columns: no sum or difference in it
    matrix Ds(columns.front().rows(), k);
    for (unsigned j = 0; j < k; ++j)
      for (unsigned i = 0; i < Ds.rows(); ++i) Ds(i, j) = columns[pick[j]](i, 0);
    const BasisJudgement w = judge(Ds, model, block);
    if (w.validity == BasisValidity::not_proved) return true;
    if (found.validity == BasisValidity::not_proved || w.validity == BasisValidity::everywhere) {
      found.Ds = Ds, found.validity = w.validity;
      found.reason = w.reason + "; its columns are sums and differences of pivot-basis columns";
    }
    return found.validity != BasisValidity::everywhere;
  });
  return found;
}

}  // namespace

const char* validity_text(BasisValidity v) {
  switch (v) {
    case BasisValidity::everywhere:
      return "everywhere";
    case BasisValidity::on_bounds:
      return "on the bounds";
    case BasisValidity::not_proved:
      return "not proved";
  }
  return "";
}

BasisChoice choose_null_space(const matrix& A, const Model& model, const Block& block) {
  const RowReduction rr = row_reduce(A);
  BasisChoice best;
  best.Ds = null_space(A);
  best.pivots = rr.pivot_columns;
  BasisJudgement v = judge(best.Ds, model, block);
  best.validity = v.validity, best.reason = v.reason;
  if (best.validity == BasisValidity::everywhere) return best;
  // Other pivot sets, in order; the default's own set is skipped.
  std::vector<matrix> pivot_bases{best.Ds};
  for_each_subset(A.cols(), A.rows(), 64, [&](const std::vector<unsigned>& pivots) {
    std::vector<unsigned> sorted = rr.pivot_columns;
    std::sort(sorted.begin(), sorted.end());
    if (pivots == sorted) return true;
    const matrix Ds = null_space_with_pivots(A, pivots);
    if (Ds.rows() == 0) return true;
    pivot_bases.push_back(Ds);
    const BasisJudgement w = judge(Ds, model, block);
    if (w.validity == BasisValidity::not_proved) return true;
    if (best.validity == BasisValidity::not_proved || w.validity == BasisValidity::everywhere) {
      best.Ds = Ds, best.pivots = pivots, best.validity = w.validity, best.reason = w.reason;
    }
    return best.validity != BasisValidity::everywhere;
  });
  if (best.validity == BasisValidity::everywhere) return best;
  const BasisChoice combined = combined_basis(pivot_bases, model, block, 400);
  if (combined.validity == BasisValidity::everywhere ||
      (combined.validity == BasisValidity::on_bounds && best.validity == BasisValidity::not_proved))
    return combined;
  if (best.validity == BasisValidity::not_proved)
    best.reason =
        "no pivot choice, nor sums and differences of their columns, gave a maximal minor (or sum of their "
        "squares) provably nonzero";
  return best;
}

}  // namespace pcdgen
