#include "symbolic/simplify.hpp"

#include <algorithm>
#include <map>
#include <sstream>
#include <vector>

#include "symbolic/canonical_order.hpp"
#include "symbolic/trig_canonical.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

ex sin_of(const ex& a);
ex cos_of(const ex& a);

// Splits an angle into (integer multiple, atom) when it is n*atom with integer n > 1.
bool integer_multiple(const ex& a, GiNaC::numeric& n, ex& atom) {
  if (!GiNaC::is_a<GiNaC::mul>(a)) return false;
  const ex coeff = a.op(a.nops() - 1);  // GiNaC keeps the numeric coefficient last
  if (!GiNaC::is_a<GiNaC::numeric>(coeff)) return false;
  const auto c = GiNaC::ex_to<GiNaC::numeric>(coeff);
  if (!c.is_pos_integer() || c <= 1 || c > 12) return false;
  n = c;
  atom = a / coeff;
  return true;
}

// True when a is −b for a product b with a positive coefficient (−θ, −2θ, −θ/2): sin(−b) = −sin b
// and cos(−b) = cos b, so that sin(θ1 − θ2) expands into sin/cos of θ1 and θ2 themselves.
bool negated(const ex& a, ex& positive) {
  if (!GiNaC::is_a<GiNaC::mul>(a)) return false;
  const ex coeff = a.op(a.nops() - 1);
  if (!GiNaC::is_a<GiNaC::numeric>(coeff) || !GiNaC::ex_to<GiNaC::numeric>(coeff).is_negative()) return false;
  positive = -a;
  return true;
}

ex sin_of(const ex& a) {
  if (ex positive; negated(a, positive)) return -sin_of(positive);
  if (GiNaC::is_a<GiNaC::add>(a)) {
    const ex first = canonical_operands(a).front(), rest = a - first;
    return sin_of(first) * cos_of(rest) + cos_of(first) * sin_of(rest);
  }
  GiNaC::numeric n;
  ex atom;
  if (integer_multiple(a, n, atom)) {
    const ex rest = (n - 1) * atom;
    return sin_of(rest) * cos_of(atom) + cos_of(rest) * sin_of(atom);
  }
  return GiNaC::sin(a);
}

ex cos_of(const ex& a) {
  if (ex positive; negated(a, positive)) return cos_of(positive);
  if (GiNaC::is_a<GiNaC::add>(a)) {
    const ex first = canonical_operands(a).front(), rest = a - first;
    return cos_of(first) * cos_of(rest) - sin_of(first) * sin_of(rest);
  }
  GiNaC::numeric n;
  ex atom;
  if (integer_multiple(a, n, atom)) {
    const ex rest = (n - 1) * atom;
    return cos_of(rest) * cos_of(atom) - sin_of(rest) * sin_of(atom);
  }
  return GiNaC::cos(a);
}

struct TrigExpander : GiNaC::map_function {
  ex operator()(const ex& e) override {
    if (GiNaC::is_the_function<GiNaC::sin_SERIAL>(e)) return sin_of(expand_trig(e.op(0)));
    if (GiNaC::is_the_function<GiNaC::cos_SERIAL>(e)) return cos_of(expand_trig(e.op(0)));
    if (GiNaC::is_the_function<GiNaC::tan_SERIAL>(e)) {
      const ex a = expand_trig(e.op(0));
      return sin_of(a) / cos_of(a);
    }
    return e.map(*this);
  }
};

// Replaces sin(a), cos(a) by symbols S_a, C_a (one pair per distinct angle a).
struct TrigToSymbols : GiNaC::map_function {
  struct Pair {
    ex angle;
    GiNaC::symbol S, C;
  };
  std::vector<Pair> pairs;

  const Pair& pair_for(const ex& angle) {
    for (const auto& p : pairs)
      if (p.angle.is_equal(angle)) return p;
    pairs.push_back({angle, GiNaC::symbol("S_"), GiNaC::symbol("C_")});
    return pairs.back();
  }
  ex operator()(const ex& e) override {
    if (GiNaC::is_the_function<GiNaC::sin_SERIAL>(e)) return pair_for(e.op(0)).S;
    if (GiNaC::is_the_function<GiNaC::cos_SERIAL>(e)) return pair_for(e.op(0)).C;
    return e.map(*this);
  }
  GiNaC::exmap back() const {
    GiNaC::exmap m;
    for (const auto& p : pairs) {
      m[p.S] = GiNaC::sin(p.angle);
      m[p.C] = GiNaC::cos(p.angle);
    }
    return m;
  }
};

// Reduces a polynomial in `x` modulo x^2 = rest (rest free of x): x^k -> x^(k mod 2) rest^(k/2).
ex reduce_square(const ex& poly, const ex& x, const ex& rest) {
  const ex p = poly.expand();
  const int degree = p.degree(x);
  if (degree < 2) return p;
  ex out = 0;
  for (int k = p.ldegree(x); k <= degree; ++k) {
    const ex c = p.coeff(x, k);
    if (c.is_zero()) continue;
    out += c * GiNaC::pow(x, k % 2) * GiNaC::pow(rest, k / 2);
  }
  return out.expand();
}

// Reduction of a numerator modulo every S^2 + C^2 - 1, eliminating S (or C when `by_cos`).
ex reduce_trig(const ex& numerator, const TrigToSymbols& trig, bool by_cos) {
  ex out = numerator;
  for (const auto& p : trig.pairs) {
    if (by_cos)
      out = reduce_square(out, p.C, 1 - GiNaC::pow(p.S, 2));
    else
      out = reduce_square(out, p.S, 1 - GiNaC::pow(p.C, 2));
  }
  return out;
}

bool is_polynomial_in_trig(const ex& e, const TrigToSymbols& trig) {
  for (const auto& p : trig.pairs)
    if (!e.is_polynomial(p.S) || !e.is_polynomial(p.C)) return false;
  return true;
}

// The numerator of e's normal form reduced modulo every S^2 + C^2 - 1 (e polynomial in S, C after
// normal), or e's numerator unreduced when it is not polynomial in them.
ex reduced_numerator(const ex& e, const TrigToSymbols& trig) {
  const ex numerator = GiNaC::normal(e).numer_denom().op(0).expand();
  if (numerator.is_zero() || trig.pairs.empty() || !is_polynomial_in_trig(numerator, trig)) return numerator;
  return reduce_trig(numerator, trig, false);
}

// Replaces every power g^(n/2), n odd, by R^n with R a symbol standing for sqrt(g), so that
// R^2 = g can be used in the reduction. Bases are mapped first: the g of an outer root may hold
// inner roots (created earlier, so reducing from the last root back to the first terminates).
// Equal bases (equal up to trigonometric identities) share one R.
struct RootsToSymbols : GiNaC::map_function {
  struct Root {
    ex base;
    GiNaC::symbol R;
  };
  explicit RootsToSymbols(const TrigToSymbols& t) : trig(t) {}
  const TrigToSymbols& trig;
  std::vector<Root> roots;

  ex operator()(const ex& e) override {
    if (GiNaC::is_a<GiNaC::power>(e) && GiNaC::is_a<GiNaC::numeric>(e.op(1))) {
      const auto x = GiNaC::ex_to<GiNaC::numeric>(e.op(1));
      if (x.is_rational() && !x.is_integer() && x.denom() == 2)
        return GiNaC::pow(root_for((*this)(e.op(0))), x.numer());
    }
    return e.map(*this);
  }
  const GiNaC::symbol& root_for(const ex& base) {
    for (const auto& r : roots)
      if (r.base.is_equal(base) || reduced_numerator(r.base - base, trig).is_zero()) return r.R;
    roots.push_back({base, GiNaC::symbol("R_")});
    return roots.back().R;
  }
};

// The first subexpression outside the class where a nonzero remainder proves nonzero: a function
// (sin and cos are symbols by now), a non-integer or symbolic power, or a floating-point number.
bool foreign_atom(const ex& e, ex& atom) {
  if (GiNaC::is_a<GiNaC::function>(e) ||
      (GiNaC::is_a<GiNaC::power>(e) &&
       !(GiNaC::is_a<GiNaC::numeric>(e.op(1)) && GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_integer())) ||
      (GiNaC::is_a<GiNaC::numeric>(e) && !GiNaC::ex_to<GiNaC::numeric>(e).is_rational())) {
    atom = e;
    return true;
  }
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (foreign_atom(e.op(i), atom)) return true;
  return false;
}

std::string text_of(const ex& e) { return canonical_text(e); }

// `classify`: on a nonzero remainder, decide between nonzero and undecided (and say why); without
// it the answer is only "zero" or "not proved zero" (is_zero_exactly, called in pivot searches).
ZeroTest zero_test_impl(const ex& e, bool classify) {
  if (e.is_zero()) return {ZeroVerdict::zero, ""};
  TrigToSymbols trig;
  const ex trig_free = trig(expand_trig(e));
  RootsToSymbols roots(trig);
  const ex rational = roots(trig_free);
  const ex nd = GiNaC::normal(rational).numer_denom();
  ex numerator = nd.op(0).expand();
  if (numerator.is_zero()) return {ZeroVerdict::zero, ""};
  // R^2 = g, from the last root back to the first (a later root's g may hold earlier roots).
  for (auto it = roots.roots.rbegin(); it != roots.roots.rend(); ++it) {
    numerator = GiNaC::normal(reduce_square(numerator, it->R, it->base)).numer_denom().op(0).expand();
    if (numerator.is_zero()) return {ZeroVerdict::zero, ""};
  }
  const bool polynomial = trig.pairs.empty() || is_polynomial_in_trig(numerator, trig);
  if (polynomial && !trig.pairs.empty()) {
    numerator = reduce_trig(numerator, trig, false);
    if (numerator.is_zero()) return {ZeroVerdict::zero, ""};
  }
  if (!classify) return {ZeroVerdict::undecided, ""};
  const GiNaC::exmap back = trig.back();
  if (!roots.roots.empty())
    return {ZeroVerdict::undecided,
            "numerator not polynomial in sin/cos and the symbols: contains sqrt(" +
                text_of(roots.roots.front().base.subs(back)) +
                "); reduced modulo sqrt(g)^2 = g it is still nonzero, which does not prove it nonzero (the square "
                "roots may satisfy further relations)"};
  ex atom;
  if (foreign_atom(numerator, atom))
    return {ZeroVerdict::undecided, "numerator not polynomial in sin/cos and the symbols: contains " +
                                        text_of(atom.subs(back)) + ", whose algebraic relations are not known"};
  if (!polynomial) return {ZeroVerdict::undecided, "numerator not polynomial in the sines and cosines"};
  for (const auto& p : trig.pairs)
    if (!GiNaC::is_a<GiNaC::symbol>(p.angle))
      return {ZeroVerdict::undecided, "sin/cos of the compound angle " + text_of(p.angle) +
                                          " (angles that are not independent symbols may be related)"};
  // The remainder a + b*S is a nonzero polynomial in independent quantities; the expression is a
  // nonzero function unless its denominator vanishes identically too (then it is nowhere defined).
  ex denominator = nd.op(1).expand();
  if (!trig.pairs.empty() && is_polynomial_in_trig(denominator, trig))
    denominator = reduce_trig(denominator, trig, false);
  if (denominator.is_zero()) return {ZeroVerdict::undecided, "the denominator vanishes identically"};
  return {ZeroVerdict::nonzero, ""};
}

// factor() with every irreducible factor expanded: factor() may return a factor collected in one
// variable, and which one depends on GiNaC's hash order, so that one run printed
// m*(dr1*r1 + dr2*(r2 - 1)) and the next m*(dr1*r1 - dr2 + dr2*r2). Expanded factors are unique.
ex factor_expanded(const ex& polynomial) {
  const ex f = GiNaC::factor(polynomial);
  auto expand_factor = [](const ex& g) {
    if (GiNaC::is_a<GiNaC::power>(g)) return GiNaC::pow(g.op(0).expand(), g.op(1));
    return g.expand();
  };
  if (!GiNaC::is_a<GiNaC::mul>(f)) return expand_factor(f);
  ex out = 1;
  for (std::size_t i = 0; i < f.nops(); ++i) out *= expand_factor(f.op(i));
  return out;
}

}  // namespace

ex expand_trig(const ex& e) {
  TrigExpander f;
  return f(e);
}

std::size_t expression_size(const ex& e) { return canonical_text(e).size(); }

ZeroTest zero_test(const ex& e) { return zero_test_impl(e, true); }

bool is_zero_exactly(const ex& e) { return zero_test_impl(e, false).verdict == ZeroVerdict::zero; }

namespace {

void collect_symbols(const ex& e, GiNaC::exset& out) {
  if (GiNaC::is_a<GiNaC::symbol>(e)) out.insert(e);
  for (std::size_t i = 0; i < e.nops(); ++i) collect_symbols(e.op(i), out);
}

// The form to print of two equal expressions: the one that depends on fewer symbols (an entry of
// the arm-cart's M2ᵀDs, (cos(ψ+θ) sin θ − cos θ sin(ψ+θ)) l ma, is −l ma sin ψ: no θ), else the
// shorter one.
bool better(const ex& candidate, const ex& current) {
  GiNaC::exset a, b;
  collect_symbols(candidate, a);
  collect_symbols(current, b);
  if (a.size() != b.size())
    return a.size() < b.size() && std::includes(b.begin(), b.end(), a.begin(), a.end(), GiNaC::ex_is_less());
  return expression_size(candidate) < expression_size(current);
}

// simplify() without the angle-addition identities: sin/cos of any argument are atoms here.
ex simplify_rational(const ex& e) {
  if (e.is_zero() || GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::symbol>(e)) return e;
  TrigToSymbols trig;
  const ex rational = trig(e);
  const ex nd = GiNaC::normal(rational).numer_denom();
  // Expanded: normal() leaves partly factored forms that depend on GiNaC's hash order (its gcd's
  // choice of main variable); an expanded polynomial is unique, whatever the run.
  ex num = nd.op(0).expand(), den = nd.op(1).expand();
  if (!trig.pairs.empty()) {
    auto shortest = [&](const ex& p) {
      ex best = p;
      if (!is_polynomial_in_trig(p, trig)) return best;
      for (bool by_cos : {false, true}) {
        const ex r = reduce_trig(p, trig, by_cos);
        if (expression_size(r) < expression_size(best)) best = r;
      }
      return best;
    };
    num = shortest(num);
    den = shortest(den);
  }
  ex out = (num / den).subs(trig.back());
  // Prefer a factored numerator/denominator when that is smaller (e.g. m*(l^2+1) over m*l^2+m).
  // (factor() is costly on large inputs; small entries, up to 600 characters, are where it helps
  // readability.)
  // factor() needs polynomials over the rationals: other functions (sqrt, exp, ...) become symbols.
  // It is given the expanded numerator and denominator (normal()'s partly factored form would be
  // factored factor by factor).
  if (expression_size(out) <= 600) {
    GiNaC::exmap atoms;
    const ex n = num.to_rational(atoms).expand(), d = den.to_rational(atoms).expand();
    const ex factored = (factor_expanded(n) / factor_expanded(d)).subs(atoms).subs(trig.back());
    if (expression_size(factored) < expression_size(out)) out = factored;
  }
  return out;
}

}  // namespace

ex simplify(const ex& e) {
  const ex out = simplify_rational(e);
  // Only sin/cos of sums, differences and multiples can hide an identity that the rational form,
  // with sin θ and cos θ reduced modulo sin² + cos² = 1 already, does not see (the formation's
  // entries have none, so its analysis pays nothing here).
  if (!has_compound_trig(e)) return out;
  const auto form = trig_canonical(e);
  if (!form) return out;
  const ex candidate = simplify_rational(*form);
  return better(candidate, out) ? candidate : out;
}

}  // namespace pcdgen
