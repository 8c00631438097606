#include "symbolic/simplify.hpp"

#include <map>
#include <vector>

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

ex sin_of(const ex& a) {
  if (GiNaC::is_a<GiNaC::add>(a)) {
    const ex first = a.op(0), rest = a - a.op(0);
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
  if (GiNaC::is_a<GiNaC::add>(a)) {
    const ex first = a.op(0), rest = a - a.op(0);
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

}  // namespace

ex expand_trig(const ex& e) {
  TrigExpander f;
  return f(e);
}

std::size_t expression_size(const ex& e) {
  std::size_t n = 1;
  for (std::size_t i = 0; i < e.nops(); ++i) n += expression_size(e.op(i));
  return n;
}

bool is_zero_exactly(const ex& e) {
  if (e.is_zero()) return true;
  TrigToSymbols trig;
  const ex rational = trig(expand_trig(e));
  const ex nd = GiNaC::normal(rational).numer_denom();
  const ex numerator = nd.op(0).expand();
  if (numerator.is_zero()) return true;
  if (trig.pairs.empty() || !is_polynomial_in_trig(numerator, trig)) return false;
  return reduce_trig(numerator, trig, false).is_zero();
}

ex simplify(const ex& e) {
  if (e.is_zero() || GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::symbol>(e)) return e;
  TrigToSymbols trig;
  const ex rational = trig(e);
  const ex nd = GiNaC::normal(rational).numer_denom();
  ex num = nd.op(0), den = nd.op(1);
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
  // (factor() is costly on large inputs; small entries are where it helps readability.)
  // factor() needs polynomials over the rationals: other functions (sqrt, exp, ...) become symbols.
  if (expression_size(out) <= 200) {
    GiNaC::exmap atoms;
    const ex polynomial = GiNaC::normal(rational).to_rational(atoms);
    const ex factored = GiNaC::factor(polynomial).subs(atoms).subs(trig.back());
    if (expression_size(factored) < expression_size(out)) out = factored;
  }
  return out;
}

}  // namespace pcdgen
