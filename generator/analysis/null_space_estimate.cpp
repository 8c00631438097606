#include "analysis/null_space_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "symbolic/expansion_estimate.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

constexpr double kHuge = 1e300;

double capped(double x) { return std::isfinite(x) ? std::min(x, kHuge) : kHuge; }

// Monomials of total degree at most d in v variables: C(v + d, v), through logarithms.
double monomials(unsigned v, double d) {
  if (v == 0 || d <= 0) return 1;
  return capped(std::exp(std::lgamma(v + d + 1) - std::lgamma(d + 1) - std::lgamma(v + 1.0)));
}

// Terms of an n×n determinant of entries of at most t terms each, by Leibniz: n!·t^n.
double leibniz(unsigned n, double t) { return capped(std::exp(std::lgamma(n + 1.0) + n * std::log(std::max(t, 1.0)))); }

double binomial(unsigned n, unsigned k) {
  if (k > n) return 0;
  return capped(std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0)));
}

// Everything that is not a sum, product or integer power counts as a variable (symbols, sin θ,
// cos θ, sqrt(g), ...), as it does for the expansions the estimate stands for.
struct Atoms {
  std::set<ex, GiNaC::ex_is_less> seen;

  // Total degree of a polynomial in the atoms (numbers have degree 0).
  double degree(const ex& e) {
    if (GiNaC::is_a<GiNaC::numeric>(e)) return 0;
    if (GiNaC::is_a<GiNaC::add>(e)) {
      double d = 0;
      for (std::size_t i = 0; i < e.nops(); ++i) d = std::max(d, degree(e.op(i)));
      return d;
    }
    if (GiNaC::is_a<GiNaC::mul>(e)) {
      double d = 0;
      for (std::size_t i = 0; i < e.nops(); ++i) d += degree(e.op(i));
      return d;
    }
    if (GiNaC::is_a<GiNaC::power>(e) && GiNaC::is_a<GiNaC::numeric>(e.op(1)) &&
        GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_pos_integer())
      return degree(e.op(0)) * GiNaC::ex_to<GiNaC::numeric>(e.op(1)).to_double();
    seen.insert(e);
    return 1;
  }
};

}  // namespace

double NullSpaceEstimate::largest() const { return std::max({basis_terms, minor_terms, squares_terms}); }

std::string NullSpaceEstimate::what() const {
  if (squares_terms >= minor_terms && squares_terms >= basis_terms) return "the sum of squares of its maximal minors";
  if (minor_terms >= basis_terms) return "its maximal minors";
  return "its entries";
}

namespace {

// The p×p minors of the rows, as bounds: each term of a minor is a product of one entry per row
// and column, so its terms are at most the permanent of the entries' term counts, and its degree
// at most the sum of the rows' largest degrees among its columns.
struct MinorBound {
  double terms = 0, degree = 0;
};

struct Rows {
  std::vector<std::vector<double>> terms, degree;  // p × ns
  unsigned variables = 0;

  MinorBound minor(const std::vector<unsigned>& columns) const {
    MinorBound out;
    const unsigned p = static_cast<unsigned>(terms.size());
    for (unsigned i = 0; i < p; ++i) {
      double d = 0;
      for (unsigned c : columns) d = std::max(d, degree[i][c]);
      out.degree += d;
    }
    // The permanent over permutations (p ≤ 8 here: at most 40 320 products of p numbers).
    std::vector<unsigned> order(columns);
    do {
      double product = 1;
      for (unsigned i = 0; i < p && product > 0; ++i) product = capped(product * terms[i][order[i]]);
      out.terms = capped(out.terms + product);
    } while (std::next_permutation(order.begin(), order.end()));
    out.terms = std::min(out.terms, monomials(variables, out.degree));
    return out;
  }
};

// Calls f on each k-subset of {0..n-1}, in lexicographic order.
template <class F>
void for_each_subset(unsigned n, unsigned k, F f) {
  std::vector<unsigned> pick(k);
  for (unsigned i = 0; i < k; ++i) pick[i] = i;
  while (true) {
    f(pick);
    int j = static_cast<int>(k) - 1;
    while (j >= 0 && pick[j] == n - k + static_cast<unsigned>(j)) --j;
    if (j < 0) return;
    ++pick[j];
    for (unsigned i = static_cast<unsigned>(j) + 1; i < k; ++i) pick[i] = pick[i - 1] + 1;
  }
}

}  // namespace

NullSpaceEstimate estimate_null_space(const Model& model, const Block& block) {
  NullSpaceEstimate out;
  const unsigned p = static_cast<unsigned>(block.rows.size()), ns = static_cast<unsigned>(block.s.size());
  if (p == 0 || ns <= p) return out;
  const unsigned k = ns - p;
  Atoms atoms;
  Rows rows;
  double largest_terms = 1, largest_degree = 0;
  for (unsigned row : block.rows) {
    // A row scaled by the lcm of its denominators has the same null space: its entries are the
    // numerators times the other entries' denominators (a bound on the lcm's cofactors).
    std::vector<ex> numerators, denominators;
    for (unsigned j : block.s) {
      const ex nd = GiNaC::numer_denom(model.constraint_s(row, j));
      numerators.push_back(nd.op(0));
      denominators.push_back(nd.op(1));
    }
    std::vector<double> terms(ns, 0), degree(ns, 0);
    for (unsigned i = 0; i < ns; ++i) {
      if (numerators[i].is_zero()) continue;
      double d = atoms.degree(numerators[i]), t = estimated_expanded_terms(numerators[i]);
      for (unsigned j = 0; j < ns; ++j)
        if (j != i && !GiNaC::is_a<GiNaC::numeric>(denominators[j])) {
          d += atoms.degree(denominators[j]);
          t = capped(t * estimated_expanded_terms(denominators[j]));
        }
      terms[i] = t, degree[i] = d;
      largest_terms = std::max(largest_terms, t), largest_degree = std::max(largest_degree, d);
    }
    rows.terms.push_back(terms), rows.degree.push_back(degree);
  }
  rows.variables = static_cast<unsigned>(atoms.seen.size());
  out.degree = static_cast<unsigned>(std::min(largest_degree, 1e9));
  out.variables = rows.variables;
  const double subsets = binomial(ns, p);
  if (p > 8 || subsets > 200) {
    // Too many minors to bound one by one: every entry as the largest, every minor as dense.
    const double d = p * largest_degree;
    out.basis_terms = std::min(monomials(rows.variables, d), leibniz(p, largest_terms));
    out.minor_terms = std::min(monomials(rows.variables, k * d), capped(std::pow(out.basis_terms, k)));
    out.squares_terms = std::min(monomials(rows.variables, 2 * k * d), capped(200 * out.minor_terms * out.minor_terms));
    return out;
  }
  // Each entry of Ds (any pivot choice) is a p×p minor of the rows. A k×k minor of Ds on the rows
  // R is det(A_P)^(k-1)·det(A without R's columns), up to the common factors the basis drops.
  std::vector<MinorBound> minors;
  MinorBound pivot;
  for_each_subset(ns, p, [&](const std::vector<unsigned>& columns) {
    minors.push_back(rows.minor(columns));
    pivot.terms = std::max(pivot.terms, minors.back().terms);
    pivot.degree = std::max(pivot.degree, minors.back().degree);
  });
  out.basis_terms = pivot.terms;
  double squares = 0, squares_degree = 0;
  for (const MinorBound& complement : minors) {  // R's complement runs over the p-subsets too
    const double degree = (k - 1) * pivot.degree + complement.degree;
    const double terms =
        std::min(monomials(rows.variables, degree), capped(std::pow(pivot.terms, k - 1) * complement.terms));
    out.minor_terms = std::max(out.minor_terms, terms);
    squares = capped(squares + terms * terms);
    squares_degree = std::max(squares_degree, 2 * degree);
  }
  out.squares_terms = std::min(monomials(rows.variables, squares_degree), squares);
  return out;
}

}  // namespace pcdgen
