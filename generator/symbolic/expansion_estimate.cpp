#include "symbolic/expansion_estimate.hpp"

#include <algorithm>
#include <cmath>

namespace pcdgen {
namespace {

constexpr double kHuge = 1e300;

double capped(double x) { return std::isfinite(x) ? std::min(x, kHuge) : kHuge; }

// Monomials of degree n in m variables: C(m + n - 1, n), in logarithms.
double monomials(double m, double n) {
  if (m <= 1 || n <= 0) return 1;
  if (m >= kHuge || n >= kHuge) return kHuge;
  return capped(std::exp(std::lgamma(m + n) - std::lgamma(n + 1) - std::lgamma(m)));
}

double angle_terms(const GiNaC::ex& arg) {
  auto term = [](const GiNaC::ex& t) -> double {
    if (GiNaC::is_a<GiNaC::numeric>(t)) return 1;
    if (GiNaC::is_a<GiNaC::mul>(t) && GiNaC::is_a<GiNaC::numeric>(t.op(t.nops() - 1))) {
      const GiNaC::numeric k = GiNaC::ex_to<GiNaC::numeric>(t.op(t.nops() - 1));
      if (k.is_integer()) return std::abs(k.to_double()) + 1;
    }
    return 2;
  };
  double out = 1;
  if (GiNaC::is_a<GiNaC::add>(arg))
    for (std::size_t i = 0; i < arg.nops(); ++i) out = capped(out * term(arg.op(i)));
  else
    out = term(arg);
  return out;
}

}  // namespace

double estimated_expanded_terms(const GiNaC::ex& e) {
  if (GiNaC::is_a<GiNaC::add>(e)) {
    double sum = 0;
    for (std::size_t i = 0; i < e.nops(); ++i) sum = capped(sum + estimated_expanded_terms(e.op(i)));
    return sum;
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    double product = 1;
    for (std::size_t i = 0; i < e.nops(); ++i) product = capped(product * estimated_expanded_terms(e.op(i)));
    return product;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    const GiNaC::ex& n = e.op(1);
    if (GiNaC::is_a<GiNaC::numeric>(n) && GiNaC::ex_to<GiNaC::numeric>(n).is_integer())
      return monomials(estimated_expanded_terms(e.op(0)), std::abs(GiNaC::ex_to<GiNaC::numeric>(n).to_double()));
    return 1;
  }
  if (GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) || GiNaC::is_the_function<GiNaC::cos_SERIAL>(e) ||
      GiNaC::is_the_function<GiNaC::tan_SERIAL>(e))
    return angle_terms(e.op(0));
  return 1;
}

}  // namespace pcdgen
