#include "symbolic/real_algebra.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace pcdgen {
using GiNaC::ex;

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
