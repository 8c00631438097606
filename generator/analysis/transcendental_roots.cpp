#include "analysis/transcendental_roots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pcdgen {
namespace {

using GiNaC::ex;
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double pi = 3.141592653589793;

struct Iv {
  double lo, hi;
  bool contains_zero() const { return lo <= 0 && hi >= 0; }
};

double down(double v) { return std::nextafter(v, -inf); }
double up(double v) { return std::nextafter(v, inf); }

Iv add(Iv a, Iv b) { return {down(a.lo + b.lo), up(a.hi + b.hi)}; }
Iv mul(Iv a, Iv b) {
  const double p[] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {down(*std::min_element(p, p + 4)), up(*std::max_element(p, p + 4))};
}
Iv power(Iv a, int k) {
  Iv out{1, 1};
  for (int i = 0; i < k; ++i) out = mul(out, a);
  if (k % 2 == 0) out.lo = std::max(0.0, out.lo);
  return out;
}

// Within two ulps of the library's value, which is within one of the exact one.
Iv widened(double v) { return {std::max(-1.0, down(down(v))), std::min(1.0, up(up(v)))}; }

// Whether some c + 2πk lies in [a, b] (generously: a point near an end counts, which only widens).
bool hits(double c, double a, double b) {
  const double k = std::ceil((a - c) / (2 * pi) - 1e-9);
  return c + 2 * pi * k <= b + 1e-9;
}

Iv sine(Iv x) {
  if (x.hi - x.lo >= 2 * pi) return {-1, 1};
  const Iv a = widened(std::sin(x.lo)), b = widened(std::sin(x.hi));
  Iv out{std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
  if (hits(pi / 2, x.lo, x.hi)) out.hi = 1;
  if (hits(-pi / 2, x.lo, x.hi)) out.lo = -1;
  return out;
}

Iv cosine(Iv x) {
  if (x.hi - x.lo >= 2 * pi) return {-1, 1};
  const Iv a = widened(std::cos(x.lo)), b = widened(std::cos(x.hi));
  Iv out{std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
  if (hits(0, x.lo, x.hi)) out.hi = 1;
  if (hits(pi, x.lo, x.hi)) out.lo = -1;
  return out;
}

// A rational as an interval containing it (CLN's conversion is within an ulp; two are allowed).
Iv number(const GiNaC::numeric& n) {
  const double v = n.to_double();
  if (!std::isfinite(v)) throw std::invalid_argument("coefficient out of range");
  return {down(down(v)), up(up(v))};
}

// p(x, S, C) as monomials c x^i S^j C^k, for evaluation over intervals.
struct Monomial {
  Iv coefficient;
  int x, s, c;
};

struct TrigPolynomial {
  std::vector<Monomial> terms;

  TrigPolynomial(const ex& p, const GiNaC::symbol& x, const GiNaC::symbol& S, const GiNaC::symbol& C) {
    const ex e = p.expand();
    const std::size_t n = GiNaC::is_a<GiNaC::add>(e) ? e.nops() : 1;
    for (std::size_t t = 0; t < n; ++t) {
      const ex term = GiNaC::is_a<GiNaC::add>(e) ? e.op(t) : e;
      if (term.is_zero()) continue;
      const int i = term.degree(x), j = term.degree(S), k = term.degree(C);
      const ex c = term.coeff(x, i).coeff(S, j).coeff(C, k);
      if (!GiNaC::is_a<GiNaC::numeric>(c) || !GiNaC::ex_to<GiNaC::numeric>(c).is_rational() || i < 0 || j < 0 || k < 0)
        throw std::invalid_argument("not a polynomial in x, sin x, cos x over the rationals");
      terms.push_back({number(GiNaC::ex_to<GiNaC::numeric>(c)), i, j, k});
    }
  }

  Iv operator()(Iv x) const {
    const Iv s = sine(x), c = cosine(x);
    Iv out{0, 0};
    for (const auto& m : terms)
      out = add(out, mul(m.coefficient, mul(power(x, m.x), mul(power(s, m.s), power(c, m.c)))));
    return out;
  }
};

// d/dx p(x, sin x, cos x) = p_x + p_S cos x − p_C sin x, again a polynomial in x, S, C.
ex derivative(const ex& p, const GiNaC::symbol& x, const GiNaC::symbol& S, const GiNaC::symbol& C) {
  return (p.diff(x) + p.diff(S) * C - p.diff(C) * S).expand();
}

// Interval division a / b for b ∌ 0.
Iv divide(Iv a, Iv b) {
  const double p[] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
  return {down(*std::min_element(p, p + 4)), up(*std::max_element(p, p + 4))};
}

struct Search {
  const TrigPolynomial& f;
  const TrigPolynomial& df;
  // Bisection stops at stop_width: a cluster or multiple root (θ − sin θ at 0) keeps f(X) ∋ 0 and
  // f'(X) ∋ 0 on every box near it, out to where the enclosures' overestimation falls below |f|,
  // and boxes of 1e-9 there would exhaust the budget (then everything after it is undecided).
  // Certified roots are shrunk further, to refine_width.
  double stop_width, refine_width;
  int budget = 20000;  // boxes examined, a bound on the time spent
  TranscendentalRoots out;

  void run(Iv x, int depth) {
    if (--budget < 0) {
      out.undecided.push_back({x.lo, x.hi});
      return;
    }
    // f over x: the natural enclosure met with the mean-value form f(m) + f'(x)(x − m), which is
    // far tighter on small boxes near a multiple root (θ − sin θ), where the natural one keeps 0.
    const Iv d = df(x);
    const double m = 0.5 * (x.lo + x.hi);
    const Iv natural = f(x), mean = add(f(Iv{m, m}), mul(d, add(x, Iv{-m, -m})));
    if (!natural.contains_zero() || !mean.contains_zero()) return;  // no root in x
    if (!d.contains_zero()) {
      // Interval Newton: every root in x lies in n.
      const Iv n = add(Iv{m, m}, mul(Iv{-1, -1}, divide(f(Iv{m, m}), d)));
      if (n.hi < x.lo || n.lo > x.hi) return;  // no root
      if (n.lo > x.lo && n.hi < x.hi) {
        Iv box = n;  // exactly one root, in n; shrink the box while it keeps shrinking
        for (int i = 0; i < 60 && box.hi - box.lo > refine_width; ++i) {
          const double c = 0.5 * (box.lo + box.hi);
          const Iv next = add(Iv{c, c}, mul(Iv{-1, -1}, divide(f(Iv{c, c}), df(box))));
          const Iv meet{std::max(box.lo, next.lo), std::min(box.hi, next.hi)};
          if (meet.lo > meet.hi || meet.hi - meet.lo >= 0.9 * (box.hi - box.lo)) break;
          box = meet;
        }
        out.roots.push_back({box.lo, box.hi});
        return;
      }
      const Iv meet{std::max(x.lo, n.lo), std::min(x.hi, n.hi)};
      if (meet.hi - meet.lo < 0.5 * (x.hi - x.lo)) return run(meet, depth + 1);
    }
    if (x.hi - x.lo <= stop_width || depth > 200) {
      out.undecided.push_back({x.lo, x.hi});
      return;
    }
    // Split off centre: a root on the split point could be proved in neither half, and the
    // midpoint of symmetric bounds is θ = 0, where roots are common.
    const double split = x.lo + 0.4815 * (x.hi - x.lo);
    run({x.lo, split}, depth + 1);
    run({split, x.hi}, depth + 1);
  }
};

// Undecided boxes closer than `gap` become one (a larger box that may hold roots is still true):
// a multiple root leaves dozens of tiny boxes with excluded gaps between them.
std::vector<RootBox> merged(std::vector<RootBox> boxes, double gap) {
  std::sort(boxes.begin(), boxes.end(), [](const RootBox& a, const RootBox& b) { return a.lo < b.lo; });
  std::vector<RootBox> out;
  for (const auto& b : boxes)
    if (!out.empty() && b.lo <= out.back().hi + gap)
      out.back().hi = std::max(out.back().hi, b.hi);
    else
      out.push_back(b);
  return out;
}

}  // namespace

TranscendentalRoots isolate_roots(const ex& p, const GiNaC::symbol& x, const GiNaC::symbol& S, const GiNaC::symbol& C,
                                  double lo, double hi) {
  if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi)) throw std::invalid_argument("bounds");
  const TrigPolynomial f(p, x, S, C), df(derivative(p, x, S, C), x, S, C);
  const double scale = std::max(1.0, std::max(std::abs(lo), std::abs(hi)));
  Search search{f, df, 1e-6 * scale, 1e-12 * scale, 20000, {}};
  search.run({lo, hi}, 0);
  TranscendentalRoots out = std::move(search.out);
  std::sort(out.roots.begin(), out.roots.end(), [](const RootBox& a, const RootBox& b) { return a.lo < b.lo; });
  // The certified boxes lie in the interiors of disjoint search boxes: distinct roots.
  out.undecided = merged(out.undecided, 1e-3 * scale);
  const ex at_zero = p.subs(GiNaC::lst{x, S, C}, GiNaC::lst{0, 0, 1});
  out.zero_is_root = at_zero.is_zero();
  return out;
}

bool no_zero_in(const ex& p, const GiNaC::symbol& x, const GiNaC::symbol& S, const GiNaC::symbol& C, double lo,
                double hi, int depth) {
  const TrigPolynomial f(p, x, S, C);
  std::vector<Iv> boxes{{lo, hi}};
  for (int level = 0; level <= depth && !boxes.empty(); ++level) {
    std::vector<Iv> next;
    for (const Iv& b : boxes) {
      if (!f(b).contains_zero()) continue;
      if (level == depth) return false;
      const double m = 0.5 * (b.lo + b.hi);
      next.push_back({b.lo, m});
      next.push_back({m, b.hi});
    }
    boxes = std::move(next);
  }
  return boxes.empty();
}

}  // namespace pcdgen
