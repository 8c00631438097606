#include "symbolic/canonical_order.hpp"

#include <algorithm>
#include <sstream>

namespace pcdgen {
namespace {

using GiNaC::ex;

// GiNaC's precedences (basic.h and the classes' precedence()): a node is parenthesised when its
// precedence is at most the level it is printed at.
constexpr unsigned exprseq_level = 10;
constexpr unsigned relational_level = 20;
constexpr unsigned add_level = 40;
constexpr unsigned mul_level = 50;
constexpr unsigned power_level = 60;

unsigned precedence(const ex& e) { return GiNaC::ex_to<GiNaC::basic>(e).precedence(); }

// Atoms and anything this printer does not take apart print as GiNaC prints them.
std::string ginac_text(const ex& e, TextStyle style, unsigned level) {
  std::ostringstream os;
  if (style == TextStyle::python)
    e.print(GiNaC::print_python(os), level);
  else
    e.print(GiNaC::print_dflt(os), level);
  return os.str();
}

bool is_sqrt(const ex& e) { return GiNaC::is_a<GiNaC::power>(e) && e.op(1).is_equal(GiNaC::numeric(1, 2)); }

// The node types printed here (their operands in canonical order); everything else is an atom.
bool taken_apart(const ex& e) {
  return GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e) || GiNaC::is_a<GiNaC::power>(e) ||
         GiNaC::is_a<GiNaC::function>(e) || GiNaC::is_a<GiNaC::relational>(e);
}

const char* relation_symbol(const ex& e) {
  if (e.info(GiNaC::info_flags::relation_equal)) return "==";
  if (e.info(GiNaC::info_flags::relation_not_equal)) return "!=";
  if (e.info(GiNaC::info_flags::relation_less)) return "<";
  if (e.info(GiNaC::info_flags::relation_less_or_equal)) return "<=";
  if (e.info(GiNaC::info_flags::relation_greater)) return ">";
  return ">=";
}

// The numeric coefficient of a sum's term or a product, printed as GiNaC's add and mul print it:
// the sign separately, a coefficient of ±1 not at all, a non-rational one parenthesised.
std::string coefficient_text(const GiNaC::numeric& c, TextStyle style, unsigned level) {
  if (c.is_equal(GiNaC::numeric(1)) || c.is_equal(GiNaC::numeric(-1))) return "";
  const GiNaC::numeric magnitude = c.csgn() == -1 ? -c : c;
  return ginac_text(magnitude, style, c.is_rational() ? 0 : level) + "*";
}

// Sort keys compare without brackets first, so I*(d-m) reads `I*(d-m)`, not `(d-m)*I`; then in
// full, so that keys equal without brackets still order.
bool key_less(const std::string& a, const std::string& b) {
  auto bare = [](const std::string& s) {
    std::string out;
    for (char c : s)
      if (c != '(' && c != ')') out += c;
    return out;
  };
  const std::string x = bare(a), y = bare(b);
  return x != y ? x < y : a < b;
}

bool is_integer_power_of_sum(const ex& e) {
  return GiNaC::is_a<GiNaC::power>(e) && GiNaC::is_a<GiNaC::add>(e.op(0)) && GiNaC::is_a<GiNaC::numeric>(e.op(1)) &&
         GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_integer();
}

}  // namespace

const std::string& CanonicalOrder::text(const ex& e, TextStyle style) {
  Memo& memo = style == TextStyle::python ? python_ : math_;
  const auto found = memo.find(e);
  if (found != memo.end()) return found->second;
  std::string t;
  if (GiNaC::is_a<GiNaC::add>(e)) {
    t = print_add(e, style);
  } else if (GiNaC::is_a<GiNaC::mul>(e) || is_integer_power_of_sum(e)) {
    t = print_product(product(e), style, mul_level);
  } else if (GiNaC::is_a<GiNaC::power>(e)) {
    if (style == TextStyle::math && is_sqrt(e))
      t = "sqrt(" + print(e.op(0), style, 0) + ")";
    else
      t = print_factor({e.op(0), e.op(1)}, style);
  } else if (GiNaC::is_a<GiNaC::function>(e)) {
    t = GiNaC::ex_to<GiNaC::function>(e).get_name() + "(";
    for (std::size_t i = 0; i < e.nops(); ++i) t += (i ? "," : "") + print(e.op(i), style, exprseq_level);
    t += ")";
  } else if (GiNaC::is_a<GiNaC::relational>(e)) {
    t = print(e.op(0), style, relational_level) + relation_symbol(e) + print(e.op(1), style, relational_level);
  } else {
    t = ginac_text(e, style, 0);
  }
  return memo.emplace(e, std::move(t)).first->second;
}

std::string CanonicalOrder::print(const ex& e, TextStyle style, unsigned level) {
  if (!taken_apart(e)) return ginac_text(e, style, level);  // atoms: parenthesised by GiNaC's rules
  const std::string& t = text(e, style);
  if (style == TextStyle::math && is_sqrt(e)) return t;  // GiNaC prints sqrt(x) unbracketed
  // A power of a sum printed with its sign moved out, -(d-m)^3, binds like a product.
  const unsigned binds = !t.empty() && t[0] == '-' ? std::min(precedence(e), mul_level) : precedence(e);
  return binds <= level ? "(" + t + ")" : t;
}

// base^exponent from its parts (never through pow(), which would re-sign a sum base).
std::string CanonicalOrder::print_factor(const Factor& f, TextStyle style) {
  if (f.exponent.is_equal(1)) return print(f.base, style, mul_level);
  return print(f.base, style, power_level) + (style == TextStyle::math ? "^" : "**") +
         print(f.exponent, style, power_level);
}

std::string CanonicalOrder::print_product(const Product& p, TextStyle style, unsigned coefficient_level) {
  std::string out = (p.coefficient.csgn() == -1 ? "-" : "") + coefficient_text(p.coefficient, style, coefficient_level);
  for (std::size_t i = 0; i < p.factors.size(); ++i) out += (i ? "*" : "") + print_factor(p.factors[i], style);
  return out;
}

std::string CanonicalOrder::print_add(const ex& e, TextStyle style) {
  std::string out;
  for (const ex& term : operands(e)) {
    if (GiNaC::is_a<GiNaC::numeric>(term)) {  // the constant, last (so never alone)
      const auto c = GiNaC::ex_to<GiNaC::numeric>(term);
      const bool negative = c.csgn() == -1;
      out += (negative ? "-" : "+") + ginac_text(negative ? -c : c, style, c.is_rational() ? 0 : add_level);
      continue;
    }
    const std::string t = print_product(product(term), style, add_level);
    out += (out.empty() || t[0] == '-' ? "" : "+") + t;
  }
  return out;
}

Product CanonicalOrder::product(const ex& e) {
  Product p{GiNaC::numeric(1), {}};
  if (GiNaC::is_a<GiNaC::numeric>(e)) return {GiNaC::ex_to<GiNaC::numeric>(e), {}};
  std::vector<ex> raw;
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    for (std::size_t i = 0; i < e.nops(); ++i) {
      if (GiNaC::is_a<GiNaC::numeric>(e.op(i)))
        p.coefficient *= GiNaC::ex_to<GiNaC::numeric>(e.op(i));
      else
        raw.push_back(e.op(i));
    }
  } else {
    raw.push_back(e);
  }
  for (const ex& f : raw) {
    if (GiNaC::is_a<GiNaC::add>(f) && negative_sum(f)) {
      p.coefficient = -p.coefficient;
      p.factors.push_back({-f, 1});           // -f is a sum again (GiNaC distributes a number over one sum)
    } else if (is_integer_power_of_sum(f)) {  // kept as parts (text() of the power comes here)
      const bool flip = negative_sum(f.op(0));
      if (flip && GiNaC::ex_to<GiNaC::numeric>(f.op(1)).is_odd()) p.coefficient = -p.coefficient;
      p.factors.push_back({flip ? -f.op(0) : f.op(0), f.op(1)});
    } else {
      p.factors.push_back({f, 1});
    }
  }
  std::vector<std::pair<std::string, Factor>> keyed;
  for (const Factor& f : p.factors) keyed.emplace_back(print_factor(f, TextStyle::math), f);
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return key_less(a.first, b.first); });
  for (std::size_t i = 0; i < keyed.size(); ++i) p.factors[i] = keyed[i].second;
  return p;
}

std::string CanonicalOrder::key_of(const Product& p) {
  std::string key;
  for (const Factor& f : p.factors) key += (key.empty() ? "" : "*") + print_factor(f, TextStyle::math);
  return key;
}

std::vector<ex> CanonicalOrder::operands(const ex& e) {
  std::vector<ex> ops;
  ops.reserve(e.nops());
  for (std::size_t i = 0; i < e.nops(); ++i) ops.push_back(e.op(i));
  if (GiNaC::is_a<GiNaC::add>(e)) {
    struct Term {
      bool number;
      std::string key;
      GiNaC::numeric coefficient;
      ex term;
    };
    std::vector<Term> terms;
    for (const ex& t : ops) {
      const Product p = product(t);
      terms.push_back({GiNaC::is_a<GiNaC::numeric>(t), key_of(p), p.coefficient, t});
    }
    std::stable_sort(terms.begin(), terms.end(), [](const Term& a, const Term& b) {
      if (a.number != b.number) return b.number;  // the constant last
      if (a.key != b.key) return key_less(a.key, b.key);
      return a.coefficient.compare(b.coefficient) < 0;
    });
    for (std::size_t i = 0; i < ops.size(); ++i) ops[i] = terms[i].term;
  } else if (GiNaC::is_a<GiNaC::mul>(e)) {
    std::vector<std::pair<std::string, ex>> keyed;
    for (const ex& f : ops) keyed.emplace_back(GiNaC::is_a<GiNaC::numeric>(f) ? std::string() : key_of(product(f)), f);
    std::stable_sort(keyed.begin(), keyed.end(),
                     [](const auto& a, const auto& b) { return key_less(a.first, b.first); });
    for (std::size_t i = 0; i < ops.size(); ++i) ops[i] = keyed[i].second;  // the coefficient ("") first
  }
  return ops;
}

bool CanonicalOrder::negative_sum(const ex& e) {
  if (const auto found = negative_.find(e); found != negative_.end()) return found->second;
  int negative = 0, positive = 0;
  for (std::size_t i = 0; i < e.nops(); ++i) (product(e.op(i)).coefficient.csgn() == -1 ? negative : positive)++;
  const bool answer =
      negative != positive ? negative > positive : product(operands(e).front()).coefficient.csgn() == -1;
  negative_.emplace(e, answer);
  return answer;
}

int CanonicalOrder::sign(const ex& e) {
  if (GiNaC::is_a<GiNaC::add>(e)) return negative_sum(e) ? -1 : 1;
  if (GiNaC::is_a<GiNaC::mul>(e) || GiNaC::is_a<GiNaC::power>(e) || GiNaC::is_a<GiNaC::numeric>(e))
    return product(e).coefficient.csgn() == -1 ? -1 : 1;
  return 1;
}

std::string CanonicalOrder::magnitude_text(const ex& e) { return sign(e) < 0 ? text(-e) : text(e); }

bool CanonicalOrder::less(const ex& a, const ex& b) { return text(a) < text(b); }

bool CanonicalLess::operator()(const ex& a, const ex& b) const {
  const std::string x = canonical_text(a), y = canonical_text(b);
  if (x != y) return x < y;
  return GiNaC::ex_is_less()(a, b);
}

namespace {

ex evaluate(const ex& e, const GiNaC::exmap& at, CanonicalOrder& order) {
  if (const auto found = at.find(e); found != at.end()) return found->second.evalf();  // symbols, sin(a), ...
  if (GiNaC::is_a<GiNaC::symbol>(e)) return e;
  // Exact numbers stay exact: an integer exponent made 2.0 would send (-0.3)^2 through the complex
  // logarithm and leave an imaginary part of 1e-20.
  if (GiNaC::is_a<GiNaC::numeric>(e)) return e;
  if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) {
    const bool sum = GiNaC::is_a<GiNaC::add>(e);
    ex value = sum ? 0 : 1;
    for (const ex& op : order.operands(e)) {
      const ex v = evaluate(op, at, order);
      value = sum ? value + v : value * v;
    }
    return value;
  }
  struct Evaluator : GiNaC::map_function {
    const GiNaC::exmap* at;
    CanonicalOrder* order;
    ex operator()(const ex& x) override { return evaluate(x, *at, *order); }
  } f;
  f.at = &at;
  f.order = &order;
  return e.map(f).evalf();
}

}  // namespace

ex canonical_evalf(const ex& e, const GiNaC::exmap& at) {
  CanonicalOrder order;
  return evaluate(e, at, order);
}

std::string canonical_text(const ex& e, TextStyle style) {
  if (!taken_apart(e)) return ginac_text(e, style, 0);
  CanonicalOrder order;
  return order.text(e, style);
}

std::vector<ex> canonical_operands(const ex& e) {
  CanonicalOrder order;
  return order.operands(e);
}

}  // namespace pcdgen
