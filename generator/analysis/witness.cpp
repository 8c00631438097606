#include "analysis/witness.hpp"

#include <cln/integer_io.h>
#include <cln/rational.h>
#include <cln/real.h>
#include <fmt/format.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::numeric;

numeric rational_near(double v) {
  return numeric(static_cast<long>(std::llround(v * 1024))) / 1024;  // exact, within 5e-4 of v
}

void collect_into(const ex& e, PointSymbols& out) {
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    out.plain.insert(e);
    return;
  }
  if (GiNaC::is_a<GiNaC::function>(e)) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    if (name == "sin" || name == "cos") {
      if (GiNaC::is_a<GiNaC::symbol>(e.op(0))) {
        out.angles.insert(e.op(0));
      } else {
        out.compound = true;
        collect_into(e.op(0), out);  // its symbols still need values for a numeric evaluation
      }
      return;
    }
  }
  for (std::size_t i = 0; i < e.nops(); ++i) collect_into(e.op(i), out);
}

// The exact rational a real CLN number (float or rational) stands for.
cln::cl_RA exact_rational(const numeric& x) { return cln::rational(cln::realpart(x.to_cl_N())); }

// v evaluated by CLN with `digits` decimal digits, if it is a real number.
std::optional<numeric> evaluate_at(const ex& v, int digits) {
  const long saved = GiNaC::Digits;
  GiNaC::Digits = digits;
  std::optional<numeric> out;
  try {
    const ex f = v.evalf();
    if (GiNaC::is_a<numeric>(f) && GiNaC::ex_to<numeric>(f).is_real()) out = GiNaC::ex_to<numeric>(f);
  } catch (const std::exception&) {  // a pole, or a function CLN cannot evaluate: no value
  }
  GiNaC::Digits = saved;
  return out;
}

}  // namespace

void PointSymbols::collect(const ex& expanded) { collect_into(expanded, *this); }

numeric exact_decimal(double v) {
  // Witnesses and rank certificates ask for every parameter of the model at each call, and a
  // formation has thousands: parsed once per value (a map lookup), not once per call.
  thread_local std::unordered_map<std::uint64_t, numeric> known;
  const auto bits = std::bit_cast<std::uint64_t>(v);
  if (const auto it = known.find(bits); it != known.end()) return it->second;
  if (known.size() > 100000) known.clear();
  char text[64];
  const auto written = std::to_chars(text, text + sizeof text, v);  // shortest round trip
  const std::string_view t(text, static_cast<std::size_t>(written.ptr - text));
  numeric digits = 0;
  int scale = 0;  // v = ± digits · 10^scale
  bool fraction = false, negative = false;
  std::size_t i = 0;
  if (i < t.size() && t[i] == '-') negative = true, ++i;
  for (; i < t.size() && t[i] != 'e'; ++i) {
    if (t[i] == '.') {
      fraction = true;
      continue;
    }
    digits = digits * 10 + (t[i] - '0');
    if (fraction) --scale;
  }
  if (i < t.size()) scale += std::stoi(std::string(t.substr(i + 1)));
  const numeric value = digits * numeric(10).power(scale);
  return known.emplace(bits, negative ? -value : value).first->second;
}

GiNaC::exmap rational_parameters(const Model& model) {
  GiNaC::exmap parameters;
  for (const auto& [symbol, value] : model.parameter_values())
    if (GiNaC::is_a<numeric>(value)) parameters[symbol] = exact_decimal(GiNaC::ex_to<numeric>(value).to_double());
  return parameters;
}

GiNaC::exmap fixed_parameter_values(const Model& model) {
  GiNaC::exmap values;
  for (const auto& p : model.parameters)
    if (!p.uncertain) values[p.name.symbol] = exact_decimal(p.value);
  return values;
}

RationalPoint rational_point(const Model& model, const PointSymbols& symbols, const GiNaC::exmap& parameters,
                             int attempt, bool full_description) {
  static const int u_num[] = {1, 2, 3, 5, 7, 4}, u_den[] = {2, 3, 4, 7, 9, 11};
  RationalPoint out;
  std::string& described = out.described;
  const std::size_t limit = full_description ? std::string::npos : 200;
  int k = attempt;
  for (const auto& a : symbols.angles) {  // a rational point on the unit circle, different per angle
    const numeric u = numeric(u_num[k % 6], u_den[(k + 1) % 6]);
    const numeric c = (1 - u * u) / (1 + u * u), s = 2 * u / (1 + u * u);
    out.trig[GiNaC::cos(a)] = c;
    out.trig[GiNaC::sin(a)] = s;
    if (described.size() < limit)
      described +=
          fmt::format("{}{}: (cos, sin) = ({}, {})", described.empty() ? "" : "; ", to_text(a), to_text(c), to_text(s));
    if (symbols.plain.count(a)) {  // the angle itself, where it appears outside sin/cos: exactly 2 atan(u)
      out.plain[a] = 2 * GiNaC::atan(u);
      if (described.size() < limit) described += fmt::format(", {} = 2 atan({})", to_text(a), to_text(u));
    }
    ++k;
  }
  for (const auto& x : symbols.plain) {
    if (symbols.angles.count(x)) continue;
    if (parameters.count(x)) {
      if (full_description)
        described += fmt::format("{}{} = {}", described.empty() ? "" : "; ", to_text(x), to_text(parameters.at(x)));
      continue;
    }
    numeric v = numeric(u_num[k % 6] + 1, u_den[k % 6]);  // a shape coordinate: inside its bounds if it has them
    for (unsigned i = 0; i < model.nr(); ++i)
      if (x.is_equal(model.r[i].symbol) && model.r_bounded[i]) {
        const auto [lo, hi] = model.r_bounds[i];
        v = rational_near(lo + (hi - lo) * (attempt + 1) / 8.0);
      }
    out.plain[x] = v;
    if (described.size() < limit)
      described += fmt::format("{}{} = {}", described.empty() ? "" : "; ", to_text(x), to_text(v));
    ++k;
  }
  return out;
}

std::string decimal_text(const numeric& x, int digits) {
  if (!x.is_real()) return to_text(x);
  cln::cl_RA q = exact_rational(x);
  if (cln::zerop(q)) return "0";
  const bool negative = cln::minusp(q);
  if (negative) q = -q;
  const cln::cl_RA ten = 10;
  long e = 0;
  const double approx = cln::double_approx(q);
  if (approx > 0 && std::isfinite(approx)) e = static_cast<long>(std::floor(std::log10(approx)));
  while (q >= cln::expt(ten, e + 1)) ++e;  // exact: 10^e <= q < 10^(e+1)
  while (q < cln::expt(ten, e)) --e;
  cln::cl_I m = cln::round1(q * cln::expt(ten, digits - 1 - e));
  if (m >= cln::expt_pos(cln::cl_I(10), digits)) {  // rounding carried into a new leading digit
    ++e;
    m = cln::round1(q * cln::expt(ten, digits - 1 - e));
  }
  std::ostringstream os;
  os << m;
  const std::string s = os.str();
  return fmt::format("{}{}.{}e{}{}", negative ? "-" : "", s.substr(0, 1), s.substr(1), e < 0 ? "-" : "+", std::labs(e));
}

std::optional<Witness> find_witness(const Model& model, const ex& residual, const std::string& entry) {
  const ex e = expand_trig(residual);
  PointSymbols symbols;
  symbols.collect(e);
  const GiNaC::exmap parameters = rational_parameters(model);
  for (int attempt = 0; attempt < kRationalPointAttempts; ++attempt) {
    const RationalPoint p = rational_point(model, symbols, parameters, attempt, true);
    ex v;
    try {
      v = GiNaC::normal(e.subs(p.trig, GiNaC::subs_options::no_pattern)
                            .subs(p.plain, GiNaC::subs_options::no_pattern)
                            .subs(parameters, GiNaC::subs_options::no_pattern));
    } catch (const std::exception&) {  // a pole of the residual at this point: try another
      continue;
    }
    Witness w{entry,
              p.described.empty() ? std::string("any (the residual is constant)") : p.described,
              "",
              false,
              {p.trig, p.plain, parameters}};
    if (GiNaC::is_a<numeric>(v) && GiNaC::ex_to<numeric>(v).is_rational()) {
      if (v.is_zero()) continue;  // this point lies on the residual's zero set
      w.value = to_text(v);
      w.exact = true;
      return w;
    }
    const auto lo = evaluate_at(v, 50), hi = evaluate_at(v, 100);
    if (!lo || !hi) continue;
    const cln::cl_RA a = exact_rational(*lo), b = exact_rational(*hi);
    const cln::cl_RA magnitude = cln::abs(b), difference = cln::abs(a - b);
    if (magnitude > cln::expt(cln::cl_RA(10), -20) && difference * cln::expt(cln::cl_RA(10), 30) < magnitude) {
      w.value = decimal_text(*hi);
      return w;
    }
  }
  return std::nullopt;
}

std::optional<numeric> largest_residual(const ex& residual, const std::vector<GiNaC::exmap>& points) {
  numeric largest = 0;
  for (const auto& point : points) {
    GiNaC::exmap exact;
    for (const auto& [symbol, value] : point)
      exact[symbol] = GiNaC::is_a<numeric>(value) ? ex(numeric(exact_rational(GiNaC::ex_to<numeric>(value)))) : value;
    const auto v = evaluate_at(residual.subs(exact, GiNaC::subs_options::no_pattern), 60);
    if (!v) return std::nullopt;
    largest = std::max(largest, GiNaC::abs(*v), [](const numeric& x, const numeric& y) { return x < y; });
  }
  return largest;
}

}  // namespace pcdgen
