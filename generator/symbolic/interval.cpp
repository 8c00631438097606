#include "symbolic/interval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "symbolic/canonical_order.hpp"

namespace pcdgen {
// The helpers' names carry iv_: the unity build puts this file into one translation unit with others.
namespace {

using GiNaC::ex;
constexpr double kIvInf = std::numeric_limits<double>::infinity();

double iv_down(double v, int ulps = 1) {
  for (int i = 0; i < ulps && std::isfinite(v); ++i) v = std::nextafter(v, -kIvInf);
  return v;
}
double iv_up(double v, int ulps = 1) {
  for (int i = 0; i < ulps && std::isfinite(v); ++i) v = std::nextafter(v, kIvInf);
  return v;
}

// libm's transcendental functions are within about 1 ulp; 4 leaves room for any libm we link.
constexpr int kIvLibmUlps = 4;

// A NaN endpoint (∞ − ∞) means nothing is known: the whole line.
Interval iv_checked(double lo, double hi) {
  if (std::isnan(lo)) lo = -kIvInf;
  if (std::isnan(hi)) hi = kIvInf;
  return {lo, hi};
}

// Products with an infinite factor: 0 × ∞ is 0, because the finite factor is exactly 0.
double iv_times(double a, double b) {
  if (a == 0 || b == 0) return 0;
  return a * b;
}

// Whether some multiple (k + offset)π, k an integer, may lie in [lo, hi] (finite), and which
// parities of k occur: bit 0 for even k, bit 1 for odd k. Conservative: π is an interval.
int iv_multiples_of_pi(double lo, double hi, double offset) {
  if (std::fabs(lo) > 1e6 || std::fabs(hi) > 1e6) return 3;  // far out, k ± 1 would not be exact: assume both
  const Interval pi = interval_pi();
  int parities = 0;
  const double first = std::floor(lo / pi.hi - offset) - 1, last = std::ceil(hi / pi.lo - offset) + 1;
  for (double k = first; k <= last; ++k) {
    const Interval m = interval_mul(interval_point(k + offset), pi);  // k + ½ is exact for these k
    if (m.hi >= lo && m.lo <= hi) parities |= std::fmod(std::fabs(k), 2.0) == 0 ? 1 : 2;
  }
  return parities;
}

Interval iv_monotone(double (*f)(double), Interval a) {
  return {iv_down(f(a.lo), kIvLibmUlps), iv_up(f(a.hi), kIvLibmUlps)};
}

Interval iv_clamp_unit(Interval a) { return {std::max(-1.0, a.lo), std::min(1.0, a.hi)}; }

Interval iv_number(const GiNaC::numeric& n) {
  if (!n.is_rational()) throw std::invalid_argument("interval: an inexact number");
  if (n.is_integer() && GiNaC::abs(n) < GiNaC::numeric(1L << 52)) return interval_point(n.to_double());
  const double v = n.to_double();
  return {iv_down(v, 2), iv_up(v, 2)};
}

std::optional<Interval> iv_reciprocal(Interval a) {
  if (a.contains_zero()) return std::nullopt;
  return Interval{iv_down(1 / a.hi), iv_up(1 / a.lo)};
}

// x^|k| for k ≥ 0, its reciprocal for k < 0 (none where x^|k| may contain 0).
std::optional<Interval> iv_signed_power(Interval magnitude, long k) {
  return k >= 0 ? std::optional<Interval>(magnitude) : iv_reciprocal(magnitude);
}

}  // namespace

Interval interval_point(double v) { return {v, v}; }

Interval interval_pi() { return {iv_down(M_PI), iv_up(M_PI)}; }

Interval interval_add(Interval a, Interval b) { return iv_checked(iv_down(a.lo + b.lo), iv_up(a.hi + b.hi)); }

Interval interval_sub(Interval a, Interval b) { return iv_checked(iv_down(a.lo - b.hi), iv_up(a.hi - b.lo)); }

Interval interval_mul(Interval a, Interval b) {
  if (a.lo == a.hi && b.lo == b.hi) {  // points: one product, rounded either way
    const double p = iv_times(a.lo, b.lo);
    return iv_checked(iv_down(p), iv_up(p));
  }
  const double p[] = {iv_times(a.lo, b.lo), iv_times(a.lo, b.hi), iv_times(a.hi, b.lo), iv_times(a.hi, b.hi)};
  double lo = p[0], hi = p[0];
  for (double v : p) lo = std::min(lo, v), hi = std::max(hi, v);
  return iv_checked(iv_down(lo), iv_up(hi));
}

std::optional<Interval> interval_div(Interval a, Interval b) {
  const auto r = iv_reciprocal(b);
  if (!r) return std::nullopt;
  return interval_mul(a, *r);
}

Interval interval_sqr(Interval a) {
  const double l = std::fabs(a.lo), h = std::fabs(a.hi);
  const double small = a.contains_zero() ? 0.0 : std::min(l, h), large = std::max(l, h);
  return {a.contains_zero() ? 0.0 : iv_down(small * small), iv_up(large * large)};
}

Interval interval_pow(Interval a, long k) {
  if (k == 0) return {1, 1};
  if (k % 2 == 0) {  // even: a function of |a|, increasing
    const Interval m = interval_sqr(a);
    Interval out = m;
    for (long i = 2; i < k; i += 2) out = interval_mul(out, m);
    return {std::max(0.0, out.lo), out.hi};
  }
  // odd: increasing; each endpoint's power as a product of point intervals keeps its rounding
  Interval lo = interval_point(a.lo), hi = interval_point(a.hi);
  Interval l = lo, h = hi;
  for (long i = 1; i < k; ++i) l = interval_mul(l, lo), h = interval_mul(h, hi);
  return {l.lo, h.hi};
}

Interval interval_cos(Interval a) {
  if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || a.width() >= 7) return {-1, 1};
  const double c1 = std::cos(a.lo), c2 = std::cos(a.hi);
  Interval out{iv_down(std::min(c1, c2), kIvLibmUlps), iv_up(std::max(c1, c2), kIvLibmUlps)};
  const int extrema = iv_multiples_of_pi(a.lo, a.hi, 0);  // cos(kπ) = (−1)^k
  if (extrema & 1) out.hi = 1;
  if (extrema & 2) out.lo = -1;
  return iv_clamp_unit(out);
}

Interval interval_sin(Interval a) {
  if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || a.width() >= 7) return {-1, 1};
  const double s1 = std::sin(a.lo), s2 = std::sin(a.hi);
  Interval out{iv_down(std::min(s1, s2), kIvLibmUlps), iv_up(std::max(s1, s2), kIvLibmUlps)};
  const int extrema = iv_multiples_of_pi(a.lo, a.hi, 0.5);  // sin((k + ½)π) = (−1)^k
  if (extrema & 1) out.hi = 1;
  if (extrema & 2) out.lo = -1;
  return iv_clamp_unit(out);
}

IntervalExpression::IntervalExpression(const ex& e, const std::vector<ex>& variables, const IntervalBox& constants) {
  std::map<ex, unsigned, GiNaC::ex_is_less> index, seen;
  for (unsigned i = 0; i < variables.size(); ++i) index[variables[i]] = i;
  CanonicalOrder order;  // the same rounding, hence the same bound, in every run
  compile(e, index, constants, order, seen);
}

unsigned IntervalExpression::compile(const ex& e, const std::map<ex, unsigned, GiNaC::ex_is_less>& variables,
                                     const IntervalBox& constants, CanonicalOrder& order,
                                     std::map<ex, unsigned, GiNaC::ex_is_less>& seen) {
  const auto known = seen.find(e);
  if (known != seen.end()) return known->second;
  Node n;
  std::vector<unsigned> operands;
  auto operand = [&](const ex& x) { operands.push_back(compile(x, variables, constants, order, seen)); };
  if (GiNaC::is_a<GiNaC::numeric>(e)) {
    n.value = iv_number(GiNaC::ex_to<GiNaC::numeric>(e));
  } else if (GiNaC::is_a<GiNaC::symbol>(e)) {
    const auto v = variables.find(e);
    const auto c = constants.find(e);
    if (v != variables.end()) {
      n.op = Op::variable, n.index = v->second;
    } else if (c != constants.end()) {
      n.value = c->second;
    } else {
      throw std::invalid_argument("interval: a symbol without an interval");
    }
  } else if (GiNaC::is_a<GiNaC::constant>(e)) {
    if (!e.is_equal(GiNaC::Pi)) throw std::invalid_argument("interval: a constant other than π");
    n.value = interval_pi();
  } else if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) {
    n.op = GiNaC::is_a<GiNaC::add>(e) ? Op::add : Op::mul;
    for (const ex& x : order.operands(e)) operand(x);
  } else if (GiNaC::is_a<GiNaC::power>(e)) {
    if (!GiNaC::is_a<GiNaC::numeric>(e.op(1)) || !GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_rational())
      throw std::invalid_argument("interval: a power with a symbolic exponent");
    const GiNaC::numeric k = GiNaC::ex_to<GiNaC::numeric>(e.op(1));
    if (GiNaC::abs(k.numer()) > 64 || k.denom() > 64) throw std::invalid_argument("interval: an exponent beyond 64");
    if (k.is_integer()) {
      n.op = Op::power, n.k = k.to_long();
    } else {
      n.op = Op::rational_power, n.p = k.numer().to_long(), n.q = k.denom().to_long();
    }
    operand(e.op(0));
  } else if (GiNaC::is_a<GiNaC::function>(e)) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    if (name == "sin")
      n.op = Op::sin;
    else if (name == "cos")
      n.op = Op::cos;
    else if (name == "tan")
      n.op = Op::tan;
    else if (name == "exp")
      n.op = Op::exp;
    else if (name == "log")
      n.op = Op::log;
    else
      throw std::invalid_argument("interval: the function " + name);
    operand(e.op(0));
  } else {
    throw std::invalid_argument("interval: an expression of an unsupported kind");
  }
  n.first = static_cast<unsigned>(args_.size()), n.count = static_cast<unsigned>(operands.size());
  args_.insert(args_.end(), operands.begin(), operands.end());
  nodes_.push_back(n);
  const unsigned id = static_cast<unsigned>(nodes_.size() - 1);
  seen[e] = id;
  return id;
}

std::optional<Interval> IntervalExpression::operator()(const std::vector<Interval>& box) const {
  std::vector<Interval> value(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    const Interval* x = n.count ? &value[args_[n.first]] : nullptr;
    Interval& out = value[i];
    switch (n.op) {
      case Op::constant:
        out = n.value;
        break;
      case Op::variable:
        if (n.index >= box.size()) throw std::invalid_argument("interval: the box has too few coordinates");
        out = box[n.index];
        break;
      case Op::add:
        out = {0, 0};
        for (unsigned j = 0; j < n.count; ++j) out = interval_add(out, value[args_[n.first + j]]);
        break;
      case Op::mul:
        out = {1, 1};
        for (unsigned j = 0; j < n.count; ++j) out = interval_mul(out, value[args_[n.first + j]]);
        break;
      case Op::power: {
        const auto p = iv_signed_power(interval_pow(*x, std::labs(n.k)), n.k);
        if (!p) return std::nullopt;
        out = *p;
        break;
      }
      case Op::rational_power: {
        // x^(p/q), q > 1: defined for x ≥ 0 only (a possibly negative base has no enclosure).
        if (x->lo < 0) return std::nullopt;
        Interval root;
        if (n.q == 2) {
          root = {std::max(0.0, iv_down(std::sqrt(x->lo))), iv_up(std::sqrt(x->hi))};
        } else {
          const double e = 1.0 / static_cast<double>(n.q);
          root = {std::max(0.0, iv_down(std::pow(x->lo, e), kIvLibmUlps)), iv_up(std::pow(x->hi, e), kIvLibmUlps)};
        }
        const auto p = iv_signed_power(interval_pow(root, std::labs(n.p)), n.p);
        if (!p) return std::nullopt;
        out = *p;
        break;
      }
      case Op::sin:
        out = interval_sin(*x);
        break;
      case Op::cos:
        out = interval_cos(*x);
        break;
      case Op::tan:
        // Increasing between poles at (k + ½)π; no enclosure across one (or over an infinite range).
        if (!std::isfinite(x->lo) || !std::isfinite(x->hi) || x->width() >= 4 || iv_multiples_of_pi(x->lo, x->hi, 0.5))
          return std::nullopt;
        out = iv_monotone(static_cast<double (*)(double)>(std::tan), *x);
        break;
      case Op::exp:
        out = iv_monotone(static_cast<double (*)(double)>(std::exp), *x);
        out.lo = std::max(0.0, out.lo);
        break;
      case Op::log:
        if (!(x->lo > 0)) return std::nullopt;
        out = iv_monotone(static_cast<double (*)(double)>(std::log), *x);
        break;
    }
  }
  if (nodes_.empty()) return std::nullopt;
  return value.back();
}

Interval interval_of(const ex& e, const IntervalBox& box) {
  std::vector<ex> variables;
  std::vector<Interval> values;
  for (const auto& [symbol, value] : box) variables.push_back(symbol), values.push_back(value);
  const auto out = IntervalExpression(e, variables)(values);
  if (!out) throw std::invalid_argument("interval: not defined on the whole box");
  return *out;
}

namespace {

// Whether x occurs in e outside the arguments of sin and cos, or inside one not of the form k·x + c.
bool aperiodic_use(const ex& e, const ex& x) {
  if (!e.has(x)) return false;
  if (e.is_equal(x)) return true;
  if (GiNaC::is_a<GiNaC::function>(e)) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    if (name == "sin" || name == "cos") {
      const ex arg = e.op(0).expand();
      const ex k = arg.coeff(x, 1);
      if (!GiNaC::is_a<GiNaC::numeric>(k) || !GiNaC::ex_to<GiNaC::numeric>(k).is_integer()) return true;
      return (arg - k * x).expand().has(x);
    }
  }
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (aperiodic_use(e.op(i), x)) return true;
  return false;
}

}  // namespace

bool periodic_in(const ex& e, const ex& x) { return !aperiodic_use(e, x); }

}  // namespace pcdgen
