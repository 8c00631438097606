#include "symbolic/expression_parser.hpp"

#include <cln/integer.h>

#include <cctype>
#include <cmath>
#include <sstream>

#include "spec/limits.hpp"
#include "symbolic/expansion_estimate.hpp"

namespace pcdgen {
namespace {

class Parser {
 public:
  Parser(const ExprText& text, const SymbolTable& table) : text_(text), s_(text.text), table_(table) {}

  GiNaC::ex parse() {
    GiNaC::ex e = sum();
    skip_space();
    if (pos_ < s_.size()) fail(pos_, "unexpected '" + std::string(1, s_[pos_]) + "' in expression");
    return e;
  }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& message) const {
    std::string shown = s_;
    for (char& c : shown)
      if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    while (!shown.empty() && shown.back() == ' ') shown.pop_back();
    throw SpecError(location_of(text_, at), message + " in '" + shown + "'");
  }

  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool accept(const char* token) {
    skip_space();
    const std::string t(token);
    if (s_.compare(pos_, t.size(), t) == 0) {
      pos_ += t.size();
      return true;
    }
    return false;
  }
  bool peek_power() {
    skip_space();
    return s_.compare(pos_, 1, "^") == 0 || s_.compare(pos_, 2, "**") == 0;
  }

  // The terms are collected and summed once: adding them one by one copies the growing sum each
  // time (10 000 terms took 3 s, 100 000 would take minutes).
  GiNaC::ex sum() {
    GiNaC::exvector terms{product()};
    for (;;) {
      if (accept("+"))
        terms.push_back(product());
      else if (accept("-"))
        terms.push_back(-product());
      else
        return terms.size() == 1 ? terms[0] : GiNaC::ex(GiNaC::add(terms));
    }
  }

  GiNaC::ex product() {
    GiNaC::ex e = unary();
    for (;;) {
      skip_space();
      if (s_.compare(pos_, 2, "**") == 0) return e;  // handled by power()
      if (accept("*")) {
        const std::size_t at = pos_;
        e *= unary();
        check_magnitude(at, e);
      } else if (accept("/")) {
        const std::size_t at = pos_;
        GiNaC::ex d = unary();
        if (d.is_zero()) fail(at, "division by zero");
        e = evaluated(at, [&] { return e / d; });
        check_magnitude(at, e);
      } else {
        return e;
      }
    }
  }

  // Nesting is bounded so that a hostile or broken spec cannot exhaust the stack.
  struct Depth {
    Parser& p;
    explicit Depth(Parser& parser, std::size_t at) : p(parser) {
      if (++p.depth_ > spec_limits().nesting)
        p.fail(at, "expression nested too deeply (more than " + std::to_string(spec_limits().nesting) + " levels) " +
                       limit_hint("nesting"));
    }
    ~Depth() { --p.depth_; }
  };

  GiNaC::ex unary() {
    const Depth guard(*this, pos_);
    if (accept("-")) return -unary();
    if (accept("+")) return unary();
    return power();
  }

  // GiNaC evaluates as it builds (log(0), tan(pi/2), 0^-1 throw): report those at the token.
  template <class F>
  GiNaC::ex evaluated(std::size_t at, F&& build) {
    try {
      return build();
    } catch (const std::exception& e) {
      fail(at, std::string("the expression is undefined here (") + e.what() + ")");
    }
  }

  // Decimal digits of the larger of numerator and denominator of a rational, from its bit length
  // (no conversion of a possibly huge number).
  static double decimal_digits(const GiNaC::numeric& x) {
    if (!x.is_rational() || x.is_zero()) return 0;
    auto log10_of = [](const GiNaC::numeric& n) {  // n a nonzero integer
      const auto bits = cln::integer_length(cln::the<cln::cl_I>(abs(n).to_cl_N()));
      if (bits < 1000) return std::log10(abs(n).to_double());
      return static_cast<double>(bits - 1) * std::log10(2.0);
    };
    return std::max(log10_of(x.numer()), log10_of(x.denom()));
  }

  // A number computed from the spec's numbers stays within the same range as a written one.
  void check_magnitude(std::size_t at, const GiNaC::ex& e) const {
    if (!GiNaC::is_a<GiNaC::numeric>(e)) return;
    const double digits = decimal_digits(GiNaC::ex_to<GiNaC::numeric>(e));
    if (std::floor(digits + 1e-9) > static_cast<double>(spec_limits().number_exponent))
      fail(at, fmt_digits(digits) + " " + limit_hint("number-exponent"));
  }
  static std::string fmt_digits(double digits) {
    return "this number has about " + std::to_string(static_cast<long long>(digits)) + " decimal digits";
  }

  // Checked before GiNaC evaluates the power: 9^(9^9) or Ih^1000000 would run for minutes or
  // exhaust memory (GiNaC computes numeric powers exactly, and expanding or factoring a
  // polynomial of degree 10^6 never ends). The sizes are estimated, nothing huge is computed.
  void check_power(std::size_t at, const GiNaC::ex& base, const GiNaC::ex& exponent) const {
    const SpecLimits& lim = spec_limits();
    // The numeric part of the exponent: all of it, or the constant term of a sum (x^(y+10^6)).
    GiNaC::numeric n = 0;
    if (GiNaC::is_a<GiNaC::numeric>(exponent)) {
      n = GiNaC::ex_to<GiNaC::numeric>(exponent);
    } else if (GiNaC::is_a<GiNaC::add>(exponent)) {
      for (std::size_t i = 0; i < exponent.nops(); ++i)
        if (GiNaC::is_a<GiNaC::numeric>(exponent.op(i))) n = GiNaC::ex_to<GiNaC::numeric>(exponent.op(i));
    }
    if (!n.is_rational()) return;
    if (GiNaC::is_a<GiNaC::numeric>(base) && GiNaC::is_a<GiNaC::numeric>(exponent)) {
      const GiNaC::numeric b = GiNaC::ex_to<GiNaC::numeric>(base);
      if (!b.is_rational()) return;
      const double magnitude = std::abs(n.to_double()) * decimal_digits(b);
      if (std::floor(magnitude + 1e-9) > static_cast<double>(lim.number_exponent))
        fail(at,
             "this power is a number of about " +
                 (magnitude < 1e18 ? std::to_string(static_cast<long long>(magnitude)) : std::string("10^18 or more")) +
                 " decimal digits " + limit_hint("number-exponent"));
      if (n.denom() > lim.exponent)
        fail(at,
             "the exponent's denominator " + to_string(n.denom()) + " is beyond the limit " + limit_hint("exponent"));
      return;
    }
    if (GiNaC::is_a<GiNaC::numeric>(base)) return;  // 2^x: no numeric part to expand
    if (abs(n.numer()) > lim.exponent || n.denom() > lim.exponent)
      fail(at, "exponent " + to_string(n) + " is beyond the limit " + limit_hint("exponent"));
  }
  static std::string to_string(const GiNaC::numeric& x) {
    std::ostringstream os;
    os << x;
    return elide_middle(os.str(), 40);
  }

  // sin(k*x) is expanded into a polynomial of degree k in sin x, cos x by the exact zero tests.
  void check_angle(std::size_t at, const std::string& name, const GiNaC::ex& arg) const {
    const long lim = spec_limits().angle_multiple;
    auto check_term = [&](const GiNaC::ex& term) {
      GiNaC::numeric k = 1;
      if (GiNaC::is_a<GiNaC::numeric>(term)) return;  // a constant phase
      if (GiNaC::is_a<GiNaC::mul>(term) && GiNaC::is_a<GiNaC::numeric>(term.op(term.nops() - 1)))
        k = GiNaC::ex_to<GiNaC::numeric>(term.op(term.nops() - 1));
      if (k.is_rational() && (abs(k.numer()) > lim || k.denom() > lim))
        fail(at, "'" + name + "' of the multiple " + to_string(k) + " of an angle is beyond the limit " +
                     limit_hint("angle-multiple"));
    };
    if (GiNaC::is_a<GiNaC::add>(arg))
      for (std::size_t i = 0; i < arg.nops(); ++i) check_term(arg.op(i));
    else
      check_term(arg);
  }

  GiNaC::ex power() {
    const std::size_t start = pos_;
    GiNaC::ex base = primary();
    if (peek_power()) {
      if (!accept("**")) accept("^");
      GiNaC::ex exponent = unary();  // right-associative: a^b^c = a^(b^c)
      check_power(start, base, exponent);
      return evaluated(start, [&] { return GiNaC::pow(base, exponent); });
    }
    return base;
  }

  GiNaC::ex primary() {
    skip_space();
    if (pos_ >= s_.size()) fail(pos_, "expression ends where a value was expected");
    const char c = s_[pos_];
    if (c == '(') {
      const std::size_t open = pos_++;
      GiNaC::ex e = sum();
      if (!accept(")")) fail(open, "unbalanced '('");
      return e;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name_or_call();
    if (static_cast<unsigned char>(c) >= 0x80) fail(pos_, "names and operators are ASCII only");
    fail(pos_, "unexpected '" + std::string(1, c) + "' where a value was expected");
  }

  // Decimal text -> exact rational, so 0.1 is 1/10 and symbolic zero tests stay exact.
  GiNaC::ex number() {
    const std::size_t start = pos_;
    std::string digits;
    long frac_digits = 0;
    while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) digits += s_[pos_++];
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) {
        digits += s_[pos_++];
        ++frac_digits;
      }
    }
    if (digits.empty()) fail(start, "malformed number");
    long exponent = 0;
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      std::size_t p = pos_ + 1;
      int sign = 1;
      if (p < s_.size() && (s_[p] == '+' || s_[p] == '-')) sign = s_[p++] == '-' ? -1 : 1;
      std::string ed;
      while (p < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p]))) ed += s_[p++];
      if (ed.empty()) fail(pos_, "malformed exponent in number");
      const long max_exponent = spec_limits().number_exponent;
      if (ed.size() > 18 || std::stol(ed) > max_exponent)
        fail(start, "number out of range: its decimal exponent is beyond " + std::to_string(max_exponent) +
                        " (spec numbers are finite doubles) " + limit_hint("number-exponent"));
      exponent = sign * std::stol(ed);
      pos_ = p;
    }
    if (static_cast<long>(digits.size()) > spec_limits().number_digits)
      fail(start, "number has too many digits (" + std::to_string(digits.size()) + ") " + limit_hint("number-digits"));
    GiNaC::numeric value(digits.c_str());
    const long scale = exponent - frac_digits;
    return value.mul(GiNaC::numeric(10).power(GiNaC::numeric(scale)));
  }

  GiNaC::ex name_or_call() {
    const std::size_t start = pos_;
    std::string name;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_'))
      name += s_[pos_++];
    if (pos_ < s_.size() && static_cast<unsigned char>(s_[pos_]) >= 0x80)
      fail(start, "names are ASCII letters, digits and '_' only");
    skip_space();
    const bool call = pos_ < s_.size() && s_[pos_] == '(';
    static const char* functions[] = {"sin", "cos", "tan", "exp", "log", "sqrt"};
    bool is_function = false;
    for (const char* f : functions) is_function |= name == f;
    if (call) {
      if (!is_function) fail(start, "unknown function '" + name + "' (allowed: sin cos tan exp log sqrt)");
      ++pos_;
      GiNaC::ex arg = sum();
      if (accept(",")) fail(pos_ - 1, "'" + name + "' takes one argument");
      if (!accept(")")) fail(start, "missing ')' after the argument of '" + name + "'");
      if (name == "sin" || name == "cos" || name == "tan") check_angle(start, name, arg);
      return evaluated(start, [&]() -> GiNaC::ex {
        if (name == "sin") return GiNaC::sin(arg);
        if (name == "cos") return GiNaC::cos(arg);
        if (name == "tan") return GiNaC::tan(arg);
        if (name == "exp") return GiNaC::exp(arg);
        if (name == "log") return GiNaC::log(arg);
        return GiNaC::sqrt(arg);
      });
    }
    if (is_function) fail(start, "function '" + name + "' needs an argument in parentheses");
    if (name == "pi") return GiNaC::Pi;
    const auto it = table_.symbols.find(name);
    if (it != table_.symbols.end()) return it->second;
    std::string why = table_.explain_unknown ? table_.explain_unknown(name) : std::string();
    fail(start, "undefined symbol '" + name + "'" + (why.empty() ? "" : " (" + why + ")"));
  }

  const ExprText& text_;
  const std::string& s_;
  const SymbolTable& table_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

namespace {

// The largest |exponent| of a non-numeric power in e: x*x*…*x is x^n without any '^' written.
double largest_exponent(const GiNaC::ex& e) {
  double out = 0;
  if (GiNaC::is_a<GiNaC::power>(e) && !GiNaC::is_a<GiNaC::numeric>(e.op(0)) && GiNaC::is_a<GiNaC::numeric>(e.op(1))) {
    const GiNaC::numeric n = GiNaC::ex_to<GiNaC::numeric>(e.op(1));
    if (n.is_rational()) out = std::max(abs(n.numer()).to_double(), n.denom().to_double());
  }
  for (std::size_t i = 0; i < e.nops(); ++i) out = std::max(out, largest_exponent(e.op(i)));
  return out;
}

}  // namespace

GiNaC::ex parse_expression(const ExprText& text, const SymbolTable& table) {
  GiNaC::ex e = Parser(text, table).parse();
  if (const double n = largest_exponent(e); n > static_cast<double>(spec_limits().exponent))
    throw SpecError(text.where, "this expression has a power with exponent " +
                                    (n < 1e15 ? std::to_string(std::llround(n)) : std::string("10^15 or more")) +
                                    " once its products are collected " + limit_hint("exponent"));
  // Estimated, not computed: expanding (a+b+c+d+e)^30 (46 376 terms) is what takes minutes.
  const double terms = estimated_expanded_terms(e);
  if (terms > static_cast<double>(spec_limits().expanded_terms))
    throw SpecError(text.where,
                    "this expression would have about " +
                        (terms < 1e15 ? std::to_string(std::llround(terms)) : std::string("10^15 or more")) +
                        " terms once multiplied out " + limit_hint("expanded-terms"));
  return e;
}

}  // namespace pcdgen
