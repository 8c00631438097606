#include "analysis/zero_set_problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "spec/limits.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen::zero_set_detail {
namespace {

using GiNaC::ex;

// Two rational points of the ring: plain variables at distinct rationals, each angle's (S, C) on
// a rational point of the unit circle, so that S² + C² = 1 holds exactly.
std::vector<GiNaC::exmap> circle_points(const Prepared& p) {
  std::vector<GiNaC::exmap> points(2);
  for (unsigned k = 0; k < 2; ++k)
    for (std::size_t i = 0; i < p.variables.size(); ++i) {
      const RingVariable& v = p.variables[i];
      const GiNaC::numeric u = GiNaC::numeric(static_cast<int>(3 + 2 * i + 5 * k), static_cast<int>(7 + 3 * k + i));
      if (v.kind == RingVariable::Kind::plain)
        points[k][v.symbol] = u;
      else if (v.kind == RingVariable::Kind::sine)
        points[k][v.symbol] = 2 * GiNaC::numeric(static_cast<int>(1 + v.angle + k), 5) /
                              (1 + GiNaC::pow(GiNaC::numeric(static_cast<int>(1 + v.angle + k), 5), 2));
      else
        points[k][v.symbol] = (1 - GiNaC::pow(GiNaC::numeric(static_cast<int>(1 + v.angle + k), 5), 2)) /
                              (1 + GiNaC::pow(GiNaC::numeric(static_cast<int>(1 + v.angle + k), 5), 2));
    }
  return points;
}

// The minor's exact value at a rational point (an exact rational: the columns are polynomials
// over ℚ in the ring's variables).
GiNaC::ex value_at(const GiNaC::matrix& m, const GiNaC::exmap& point) {
  GiNaC::matrix v(m.rows(), m.cols());
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j) v(i, j) = m(i, j).subs(point, GiNaC::subs_options::no_pattern);
  return v.determinant();
}

// A few maximal minors, each reduced with the trigonometric identities: one that is a nonzero
// number (the coin's ρ² = ρ²(sin²θ + cos²θ)) settles the question without a Gröbner basis. A
// minor is expanded only when its values at two points of the ring (on the circles) are equal and
// nonzero: a constant modulo S² + C² − 1 takes one value at every such point, so a minor whose
// values differ is not one, and the 24 symbolic determinants of large spans (a 4×4 of degree-6
// entries: minutes) are not computed to find that out.
bool some_minor_is_constant(const Prepared& p) {
  const unsigned n = static_cast<unsigned>(p.columns.size()), d = p.dimension;
  if (n < d || d == 0) return false;
  const std::vector<GiNaC::exmap> points = circle_points(p);
  std::vector<unsigned> pick(d);
  for (unsigned i = 0; i < d; ++i) pick[i] = i;
  for (int tried = 0; tried < 24; ++tried) {
    GiNaC::matrix m(d, d);
    for (unsigned j = 0; j < d; ++j)
      for (unsigned i = 0; i < d; ++i) m(i, j) = p.columns[pick[j]][i];
    const ex first = value_at(m, points[0]);
    if (!first.is_zero() && (first - value_at(m, points[1])).is_zero()) {
      const ex minor = simplify(p.ring->to_spec(m.determinant()));
      if (GiNaC::is_a<GiNaC::numeric>(minor) && !minor.is_zero()) return true;
    }
    int k = static_cast<int>(d) - 1;
    while (k >= 0 && pick[k] == n - d + static_cast<unsigned>(k)) --k;
    if (k < 0) break;
    ++pick[k];
    for (unsigned i = static_cast<unsigned>(k) + 1; i < d; ++i) pick[i] = pick[i - 1] + 1;
  }
  return false;
}

// Total degree of an expanded polynomial in the ring's variables.
double total_degree(const ex& polynomial, const std::vector<RingVariable>& variables) {
  double out = 0;
  const ex e = polynomial.expand();
  const std::size_t terms = GiNaC::is_a<GiNaC::add>(e) ? e.nops() : 1;
  for (std::size_t t = 0; t < terms; ++t) {
    const ex term = GiNaC::is_a<GiNaC::add>(e) ? e.op(t) : e;
    double d = 0;
    for (const auto& v : variables) d += term.degree(v.symbol);
    out = std::max(out, d);
  }
  return out;
}

// The terms of the largest maximal minor once multiplied out, bounded as the null-space estimate
// bounds its minors (analysis/null_space_estimate.hpp): the smaller of the monomials of the
// largest degree a minor can reach, C(v + D, v), and the Leibniz bound d!·Π t over the d columns
// of most terms. Singular would be given every maximal minor of that size: its Gröbner basis of
// such an ideal runs into its wall-clock limit (120 s) without an answer.
double largest_minor_terms(const Prepared& p) {
  std::vector<double> degrees, terms;
  for (const auto& column : p.columns) {
    double d = 0, t = 1;
    for (const auto& e : column) {
      d = std::max(d, total_degree(e, p.variables));
      t = std::max(t, static_cast<double>(GiNaC::is_a<GiNaC::add>(e) ? e.nops() : 1));
    }
    degrees.push_back(d), terms.push_back(t);
  }
  std::sort(degrees.rbegin(), degrees.rend());
  std::sort(terms.rbegin(), terms.rend());
  double degree = 0, leibniz = std::lgamma(p.dimension + 1.0);
  for (unsigned i = 0; i < p.dimension && i < degrees.size(); ++i) degree += degrees[i], leibniz += std::log(terms[i]);
  const double v = static_cast<double>(p.variables.size());
  const double monomials = std::lgamma(v + degree + 1) - std::lgamma(degree + 1) - std::lgamma(v + 1);
  return std::exp(std::min({monomials, leibniz, 690.0}));
}

}  // namespace

double binomial(unsigned n, unsigned k) {
  double b = 1;
  for (unsigned i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b;
}

void prepare(const Model& model, const RankDropProblem& problem, Prepared& p) {
  p.ring = std::make_unique<TrigRing>(model, problem.shape);
  p.dimension = problem.dimension;
  p.result.label = problem.label;
  auto convert = [&](const std::vector<ex>& column, std::vector<ex>& scaled) {
    std::vector<TrigRing::Fraction> entries;
    ex denominator = 1;
    for (const auto& e : column) {
      std::string why;
      auto f = p.ring->to_ring(e, why);
      if (!f) {
        p.result.status = ZeroSetStatus::not_computed;
        p.result.reason = "an entry is not polynomial in the coordinates, sin and cos: " + why;
        return false;
      }
      denominator = GiNaC::lcm(denominator, f->denominator);
      entries.push_back(*f);
    }
    // Scaling a vector by its denominators' lcm keeps the span wherever the vector is defined.
    for (const auto& f : entries)
      scaled.push_back(GiNaC::expand(f.numerator * GiNaC::quo(denominator, f.denominator, GiNaC::symbol()).expand()));
    return true;
  };
  for (const auto& column : problem.columns) {
    std::vector<ex> scaled;
    if (!convert(column, scaled)) return;
    if (std::all_of(scaled.begin(), scaled.end(), [](const ex& e) { return e.is_zero(); })) continue;
    const bool duplicate = std::any_of(p.columns.begin(), p.columns.end(), [&](const std::vector<ex>& c) {
      for (std::size_t i = 0; i < c.size(); ++i)
        if (!c[i].is_equal(scaled[i])) return false;
      return true;
    });
    if (!duplicate) p.columns.push_back(scaled);
  }
  p.exclude_dimension = problem.exclude_dimension;
  for (const auto& column : problem.exclude_columns) {
    std::vector<ex> scaled;
    if (!convert(column, scaled)) return;
    p.exclude.push_back(scaled);
  }
  p.variables = p.ring->variables();
  p.result.status = ZeroSetStatus::computed;
  // Constant vectors spanning everything: some maximal minor is a nonzero number.
  GiNaC::matrix constant(p.dimension, 0);
  std::vector<std::vector<ex>> constants;
  for (const auto& c : p.columns)
    if (std::all_of(c.begin(), c.end(), [](const ex& e) { return GiNaC::is_a<GiNaC::numeric>(e); }))
      constants.push_back(c);
  if (constants.size() >= p.dimension) {
    GiNaC::matrix m(static_cast<unsigned>(constants.size()), p.dimension);
    for (unsigned j = 0; j < constants.size(); ++j)
      for (unsigned i = 0; i < p.dimension; ++i) m(j, i) = constants[j][i];
    if (m.rank() == p.dimension) {
      p.result.reason = "a maximal minor is a nonzero constant: the rank never drops";
      return;
    }
  }
  if (some_minor_is_constant(p)) {
    p.result.reason = "a maximal minor is a nonzero constant: the rank never drops";
    return;
  }
  if (p.columns.size() < p.dimension) {
    p.result.status = ZeroSetStatus::not_applicable;
    p.result.reason = "fewer independent vectors than the dimension: no full rank to lose";
    return;
  }
  if (const double terms = largest_minor_terms(p); terms > static_cast<double>(spec_limits().expanded_terms)) {
    p.result.status = ZeroSetStatus::not_computed;
    p.result.reason = fmt::format(
        "too large: its maximal minors would have up to about {:.0f} terms once multiplied out (estimated from the "
        "vectors' degrees and terms; limit expanded-terms = {}), so Singular is not run on them",
        terms, spec_limits().expanded_terms);
    return;
  }
  const double minors = binomial(static_cast<unsigned>(p.columns.size()), p.dimension);
  if (minors > 1e6) {  // options.max_minors is applied by the caller
    p.result.status = ZeroSetStatus::not_computed;
    p.result.reason = fmt::format("{:.0f} maximal minors ({} vectors of length {}) exceed the limit", minors,
                                  p.columns.size(), p.dimension);
  }
}

}  // namespace pcdgen::zero_set_detail
