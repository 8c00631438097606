#include "emit/cpp_printer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "symbolic/canonical_order.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

// Precedence levels: 0 sum, 1 product, 2 unary minus / power operand, 3 atom.
struct Printed {
  std::string text;
  int level;
};

std::string wrap(const Printed& p, int needed) { return p.level < needed ? "(" + p.text + ")" : p.text; }

Printed print(const ex& e, const CppNames& names);

bool is_integer_power_of_sum(const ex& e) {
  return GiNaC::is_a<GiNaC::power>(e) && GiNaC::is_a<GiNaC::add>(e.op(0)) && GiNaC::is_a<GiNaC::numeric>(e.op(1)) &&
         GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_integer();
}

Printed print_numeric(const GiNaC::numeric& v) {
  if (v.is_integer() && GiNaC::abs(v) < GiNaC::numeric(1L << 52)) {
    const long i = v.to_long();
    return {cpp_double(static_cast<double>(i)), i < 0 ? 2 : 3};
  }
  // A quotient of exactly representable integers: the compiler rounds it once, correctly.
  const GiNaC::numeric limit(9007199254740992L);  // 2^53
  if (v.is_rational() && GiNaC::abs(v.numer()) < limit && v.denom() < limit) {
    const long num = v.numer().to_long(), den = v.denom().to_long();
    return {fmt::format("({}/{})", cpp_double(static_cast<double>(num)), cpp_double(static_cast<double>(den))), 3};
  }
  const double d = v.to_double();
  return {cpp_double(d), d < 0 ? 2 : 3};
}

Printed print_power(const ex& base, const ex& exponent, const CppNames& names) {
  if (GiNaC::is_a<GiNaC::numeric>(exponent)) {
    const auto p = GiNaC::ex_to<GiNaC::numeric>(exponent);
    if (p.is_integer() && GiNaC::abs(p) <= 16) {
      const long k = std::labs(p.to_long());
      const std::string b = wrap(print(base, names), 3);
      std::string product = b;
      for (long i = 1; i < k; ++i) product += "*" + b;
      if (p.to_long() > 0) return {product, k == 1 ? 3 : 1};
      return {"1.0/" + (k == 1 ? product : "(" + product + ")"), 1};
    }
    if (p == GiNaC::numeric(1, 2)) return {"std::sqrt(" + print(base, names).text + ")", 3};
    if (p == GiNaC::numeric(-1, 2)) return {"1.0/std::sqrt(" + print(base, names).text + ")", 1};
  }
  return {"std::pow(" + print(base, names).text + ", " + print(exponent, names).text + ")", 3};
}

// Sums of more terms than this are printed as a tree of parenthesised halves: C++ adds left to
// right, and a chain of 128 dependent additions (a formation's ϕs over its edges) costs 128
// additions' latency where the tree, with leaves of up to 16 terms, costs 18 (15 in a leaf, 3 levels).
constexpr std::size_t sum_chain_limit = 16;

// terms[first, last) as a sum.
std::string print_sum(const std::vector<ex>& terms, std::size_t first, std::size_t last, const CppNames& names) {
  if (last - first > sum_chain_limit) {
    const std::size_t middle = first + (last - first) / 2;
    return "(" + print_sum(terms, first, middle, names) + ") + (" + print_sum(terms, middle, last, names) + ")";
  }
  std::string out;
  for (std::size_t i = first; i < last; ++i) {
    const Printed term = print(terms[i], names);
    if (i == first)
      out = term.text;
    else if (!term.text.empty() && term.text[0] == '-')
      out += " - " + term.text.substr(1);
    else
      out += " + " + term.text;
  }
  return out;
}

Printed print(const ex& e, const CppNames& names) {
  if (GiNaC::is_a<GiNaC::numeric>(e)) return print_numeric(GiNaC::ex_to<GiNaC::numeric>(e));
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    const auto it = names.find(e);
    if (it == names.end()) {
      std::ostringstream os;
      os << e;
      throw std::runtime_error("internal error: no C++ name for symbol " + os.str());
    }
    return {it->second, 3};
  }
  if (GiNaC::is_a<GiNaC::constant>(e)) {
    if (e.is_equal(GiNaC::Pi)) return {"3.14159265358979323846", 3};
    throw std::runtime_error("internal error: unsupported constant in emitted code");
  }
  if (GiNaC::is_a<GiNaC::add>(e)) {
    // Terms (and below, factors) in canonical order, not GiNaC's hash order: the same model always
    // prints the same code.
    const std::vector<ex> terms = canonical_operands(e);
    return {print_sum(terms, 0, terms.size(), names), 0};
  }
  if (GiNaC::is_a<GiNaC::mul>(e) || is_integer_power_of_sum(e)) {
    // Numerator factors, then denominator factors (negative integer powers) after one '/'. The
    // canonical Product also fixes the sign of sum factors: GiNaC stores (m-d)^2 or (d-m)^2 by
    // its hash order, and both print alike.
    CanonicalOrder order;
    const Product product = order.product(e);
    GiNaC::numeric coefficient = product.coefficient;
    const bool negative = coefficient.csgn() == -1;
    if (negative) coefficient = -coefficient;
    std::string numerator = coefficient.is_equal(1) ? "" : wrap(print_numeric(coefficient), 2), denominator;
    int den_count = 0;
    for (const Factor& factor : product.factors) {
      ex base = factor.base, exponent = factor.exponent;
      if (exponent.is_equal(1) && GiNaC::is_a<GiNaC::power>(base)) exponent = base.op(1), base = base.op(0);
      if (GiNaC::is_a<GiNaC::numeric>(exponent) && GiNaC::ex_to<GiNaC::numeric>(exponent).is_integer() &&
          GiNaC::ex_to<GiNaC::numeric>(exponent).is_negative()) {
        denominator += (denominator.empty() ? "" : "*") + wrap(print_power(base, -exponent, names), 2);
        ++den_count;
        continue;
      }
      const Printed f = exponent.is_equal(1) ? print(base, names) : print_power(base, exponent, names);
      numerator += (numerator.empty() ? "" : "*") + wrap(f, 2);
    }
    if (numerator.empty()) numerator = "1.0";
    std::string out = numerator;
    if (!denominator.empty()) out += "/" + (den_count > 1 ? "(" + denominator + ")" : denominator);
    if (negative) return {"-" + (out.find_first_of("+-") != std::string::npos ? "(" + out + ")" : out), 2};
    return {out, 1};
  }
  if (GiNaC::is_a<GiNaC::power>(e)) return print_power(e.op(0), e.op(1), names);
  if (GiNaC::is_a<GiNaC::function>(e)) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    static const char* allowed[] = {"sin", "cos", "tan", "exp", "log", "abs"};
    for (const char* a : allowed)
      if (name == a)
        return {std::string("std::") + (name == "abs" ? "fabs" : name) + "(" + print(e.op(0), names).text + ")", 3};
    throw std::runtime_error("internal error: cannot emit function " + name);
  }
  std::ostringstream os;
  os << e;
  throw std::runtime_error("internal error: cannot emit expression " + os.str());
}

}  // namespace

std::string cpp_expression(const ex& e, const CppNames& names) { return print(e, names).text; }

std::string cpp_double(double v) {
  std::string s = fmt::format("{}", v);  // shortest representation that round-trips
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace pcdgen
