#include "symbolic/expression_parser.hpp"

#include <cctype>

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

  GiNaC::ex sum() {
    GiNaC::ex e = product();
    for (;;) {
      if (accept("+"))
        e += product();
      else if (accept("-"))
        e -= product();
      else
        return e;
    }
  }

  GiNaC::ex product() {
    GiNaC::ex e = unary();
    for (;;) {
      skip_space();
      if (s_.compare(pos_, 2, "**") == 0) return e;  // handled by power()
      if (accept("*")) {
        e *= unary();
      } else if (accept("/")) {
        const std::size_t at = pos_;
        GiNaC::ex d = unary();
        if (d.is_zero()) fail(at, "division by zero");
        e = evaluated(at, [&] { return e / d; });
      } else {
        return e;
      }
    }
  }

  // Nesting is bounded so that a hostile or broken spec cannot exhaust the stack.
  struct Depth {
    Parser& p;
    explicit Depth(Parser& parser, std::size_t at) : p(parser) {
      if (++p.depth_ > kMaxDepth) p.fail(at, "expression nested too deeply (more than 256 levels)");
    }
    ~Depth() { --p.depth_; }
  };
  static constexpr int kMaxDepth = 256;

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

  GiNaC::ex power() {
    const std::size_t start = pos_;
    GiNaC::ex base = primary();
    if (peek_power()) {
      if (!accept("**")) accept("^");
      GiNaC::ex exponent = unary();  // right-associative: a^b^c = a^(b^c)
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
      if (ed.size() > 3 || std::stol(ed) > 300)
        fail(start, "number out of range: it must be a finite double (decimal exponent at most 300)");
      exponent = sign * std::stol(ed);
      pos_ = p;
    }
    if (digits.size() > 40) fail(start, "number has too many digits");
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

GiNaC::ex parse_expression(const ExprText& text, const SymbolTable& table) { return Parser(text, table).parse(); }

}  // namespace pcdgen
