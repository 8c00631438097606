#include "symbolic/real_algebra.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace pcdgen {
namespace {

using GiNaC::ex;
constexpr double inf = std::numeric_limits<double>::infinity();

double down(double v) { return std::isfinite(v) ? std::nextafter(v, -inf) : v; }
double up(double v) { return std::isfinite(v) ? std::nextafter(v, inf) : v; }

// Products with an infinite factor: 0 × ∞ is 0 here, because the finite factor is exactly 0.
double times(double a, double b) {
  if (a == 0 || b == 0) return 0;
  return a * b;
}

Interval add(Interval a, Interval b) { return {down(a.lo + b.lo), up(a.hi + b.hi)}; }

Interval mul(Interval a, Interval b) {
  const double p[] = {times(a.lo, b.lo), times(a.lo, b.hi), times(a.hi, b.lo), times(a.hi, b.hi)};
  double lo = p[0], hi = p[0];
  for (double v : p) lo = std::min(lo, v), hi = std::max(hi, v);
  return {down(lo), up(hi)};
}

Interval power(Interval a, long k) {
  if (k == 0) return {1, 1};
  Interval out = a;
  for (long i = 1; i < k; ++i) out = mul(out, a);
  if (k % 2 == 0) out.lo = std::max(0.0, out.lo);  // even powers are nonnegative
  return out;
}

Interval number(const GiNaC::numeric& n) {
  if (!n.is_rational()) throw std::invalid_argument("interval_of: inexact number");
  const double v = n.to_double();
  return {down(v), up(v)};
}

}  // namespace

Interval interval_of(const ex& e, const std::map<ex, Interval, GiNaC::ex_is_less>& box) {
  if (GiNaC::is_a<GiNaC::numeric>(e)) return number(GiNaC::ex_to<GiNaC::numeric>(e));
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    const auto it = box.find(e);
    if (it == box.end()) throw std::invalid_argument("interval_of: symbol outside the box");
    return it->second;
  }
  if (GiNaC::is_a<GiNaC::add>(e)) {
    Interval sum{0, 0};
    for (std::size_t i = 0; i < e.nops(); ++i) sum = add(sum, interval_of(e.op(i), box));
    return sum;
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    Interval product{1, 1};
    for (std::size_t i = 0; i < e.nops(); ++i) product = mul(product, interval_of(e.op(i), box));
    return product;
  }
  if (GiNaC::is_a<GiNaC::power>(e) && GiNaC::is_a<GiNaC::numeric>(e.op(1)) &&
      GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_pos_integer())
    return power(interval_of(e.op(0), box), GiNaC::ex_to<GiNaC::numeric>(e.op(1)).to_long());
  throw std::invalid_argument("interval_of: not a polynomial");
}

int real_root_count(const ex& p, const GiNaC::symbol& x) {
  // Square-free part first, so multiple roots count once and the chain is proper.
  ex f = p.expand();
  if (f.degree(x) <= 0) return 0;
  const ex g = GiNaC::gcd(f, f.diff(x));
  f = GiNaC::quo(f, g, x).expand();
  std::vector<ex> chain{f, f.diff(x).expand()};
  while (chain.back().degree(x) > 0 || !chain.back().is_zero()) {
    const ex r = (-GiNaC::rem(chain[chain.size() - 2], chain.back(), x)).expand();
    if (r.is_zero()) break;
    chain.push_back(r);
    if (r.degree(x) == 0) break;
  }
  // Sign changes at ±∞ are read off the leading coefficients.
  auto changes = [&](bool at_plus) {
    int count = 0, last = 0;
    for (const ex& q : chain) {
      const int d = q.degree(x);
      const GiNaC::numeric lc = GiNaC::ex_to<GiNaC::numeric>(q.lcoeff(x));
      int sign = lc.is_positive() ? 1 : (lc.is_zero() ? 0 : -1);
      if (!at_plus && d % 2 == 1) sign = -sign;
      if (sign == 0) continue;
      if (last != 0 && sign != last) ++count;
      last = sign;
    }
    return count;
  };
  return changes(false) - changes(true);
}

}  // namespace pcdgen
