#pragma once
// A canonical order for the operands of sums and products, and text printed in that order.
//
// GiNaC keeps the operands of an add or mul sorted by hash values that mix in type-information
// addresses (which move with address-space randomisation) and symbol serial numbers (which depend
// on how many symbols the process created before). Its own printers follow that order, so the
// same expression can print as `m*d^2+Ih` in one run and `Ih+d^2*m` in the next. Everything pcdgen
// turns into text (reports, messages, Singular scripts, generated C++) goes through this order
// instead, so equal inputs give byte-equal outputs whatever the process did before.
//
// GiNaC also normalises the sign of a sum raised to an integer power by its hash-first term, so
// x/(m-d) is stored as x*(m-d)^(-1) in one run and -x*(d-m)^(-1) in another: the canonical form
// therefore also fixes the sign of every sum that is a factor (see Product).
//
// The order: a product's numeric coefficient first, then its factors by their canonical text; a
// sum's terms by the canonical text of the term without its numeric coefficient (ties by the
// coefficient), the numeric constant last. Canonical text is GiNaC's dflt notation (`^`, `x^(-1)`,
// `sqrt(x)`) or its Python notation (`**`) with every sum and product in that order.
#include <ginac/ginac.h>

#include <string>
#include <unordered_map>
#include <vector>

namespace pcdgen {

enum class TextStyle {
  math,    // GiNaC's dflt notation: x^2, sqrt(x)
  python,  // GiNaC's print_python notation (sympy reads it): x**2, x**(1/2)
};

// Canonical texts and operand orders, memoised per expression: keep one object for a batch of
// related expressions (shared subexpressions are printed once). Not for iteration: the memo is
// only looked up.
// A factor of a product up to sign: base^exponent, where base^exponent must not be rebuilt with
// pow() (GiNaC would flip the sign of an add base back by its hash order); exponent 1 means the
// base itself.
struct Factor {
  GiNaC::ex base, exponent;
};

// A product as coefficient * factors, the factors in canonical order and every add among them
// (alone or as the base of an integer power) in canonical sign, its sign moved to the coefficient.
// GiNaC keeps (m-d)^2 or (d-m)^2 by its hash order; both come out as the same Product.
struct Product {
  GiNaC::numeric coefficient;
  std::vector<Factor> factors;
};

// Canonical texts and operand orders, memoised per expression: keep one object for a batch of
// related expressions (shared subexpressions are printed once). Not for iteration: the memo is
// only looked up.
class CanonicalOrder {
 public:
  // The canonical text of e in `style`.
  const std::string& text(const GiNaC::ex& e, TextStyle style = TextStyle::math);

  // The operands of e in canonical order: for a sum its terms (by their products' factors, the
  // numeric constant last), for a product its factors (the numeric coefficient first); for
  // anything else op(0), …, op(nops()-1), whose order is structural already.
  std::vector<GiNaC::ex> operands(const GiNaC::ex& e);

  // e (any expression) as a product; a product of one factor for a non-product.
  Product product(const GiNaC::ex& e);

  // Whether the sum e is the negative of its canonical sign: more negative than positive
  // coefficients, or as many and the first term in canonical order negative. Exactly one of a
  // and -a is negative.
  bool negative_sum(const GiNaC::ex& e);

  // e = sign * |e|, with |e| equal for e and -e: -1 for a sum in negative sign, a product or power
  // whose Product coefficient is negative, a negative number; else 1.
  int sign(const GiNaC::ex& e);
  // The canonical text of |e| (equal for e and -e).
  std::string magnitude_text(const GiNaC::ex& e);

  // A strict weak order on expressions by canonical text (equal texts compare equivalent).
  bool less(const GiNaC::ex& a, const GiNaC::ex& b);

 private:
  using Memo = std::unordered_map<GiNaC::ex, std::string, std::hash<GiNaC::ex>, GiNaC::ex_is_equal>;
  std::string print(const GiNaC::ex& e, TextStyle style, unsigned level);
  std::string print_factor(const Factor& f, TextStyle style);
  std::string print_product(const Product& p, TextStyle style, unsigned coefficient_level);
  std::string print_add(const GiNaC::ex& e, TextStyle style);
  std::string key_of(const Product& p);
  Memo math_;
  Memo python_;
  std::unordered_map<GiNaC::ex, bool, std::hash<GiNaC::ex>, GiNaC::ex_is_equal> negative_;
};

// A strict weak order by canonical text, for sets and maps whose iteration order reaches output
// (GiNaC::ex_is_less is hash order). Distinct expressions with equal text (two symbols of one
// name) fall back to ex_is_less so that neither is lost.
struct CanonicalLess {
  bool operator()(const GiNaC::ex& a, const GiNaC::ex& b) const;
};

// The value of e with the symbols of `at` replaced by numbers, evaluated in floating point with
// sums and products taken in canonical order (GiNaC's subs + evalf adds in hash order, so the
// last bits, and so the residuals printed in reports, would change from run to run).
GiNaC::ex canonical_evalf(const GiNaC::ex& e, const GiNaC::exmap& at);

// One-off conveniences (a fresh memo each call).
std::string canonical_text(const GiNaC::ex& e, TextStyle style = TextStyle::math);
std::vector<GiNaC::ex> canonical_operands(const GiNaC::ex& e);

}  // namespace pcdgen
