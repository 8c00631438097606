#include "symbolic/trig_canonical.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "symbolic/canonical_order.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

bool is_trig(const ex& e) {
  return GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) || GiNaC::is_the_function<GiNaC::cos_SERIAL>(e) ||
         GiNaC::is_the_function<GiNaC::tan_SERIAL>(e);
}

// One (S, C) pair per distinct angle, in the order of the angles' canonical text, so that the
// reduction (and with it the form) does not depend on the order the angles were met in.
struct Angle {
  std::string text;
  ex angle;
  GiNaC::symbol S, C;
};

void collect_angles(const ex& e, std::vector<Angle>& angles) {
  if (GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) || GiNaC::is_the_function<GiNaC::cos_SERIAL>(e)) {
    const ex& a = e.op(0);
    if (std::none_of(angles.begin(), angles.end(), [&](const Angle& p) { return p.angle.is_equal(a); }))
      angles.push_back({canonical_text(a), a, GiNaC::symbol("S_"), GiNaC::symbol("C_")});
  }
  for (std::size_t i = 0; i < e.nops(); ++i) collect_angles(e.op(i), angles);
}

struct ToSymbols : GiNaC::map_function {
  const std::vector<Angle>& angles;
  explicit ToSymbols(const std::vector<Angle>& a) : angles(a) {}
  ex operator()(const ex& e) override {
    const bool sine = GiNaC::is_the_function<GiNaC::sin_SERIAL>(e);
    if (sine || GiNaC::is_the_function<GiNaC::cos_SERIAL>(e))
      for (const auto& p : angles)
        if (p.angle.is_equal(e.op(0))) return sine ? ex(p.S) : ex(p.C);
    return e.map(*this);
  }
};

// p modulo S² = 1 − C²: S^k → S^(k mod 2) (1 − C²)^(k div 2).
ex reduce_sine(const ex& polynomial, const Angle& a) {
  const ex p = polynomial.expand();
  const int degree = p.degree(a.S);
  if (degree < 2) return p;
  ex out = 0;
  for (int k = p.ldegree(a.S); k <= degree; ++k) {
    const ex c = p.coeff(a.S, k);
    if (!c.is_zero()) out += c * GiNaC::pow(a.S, k % 2) * GiNaC::pow(1 - GiNaC::pow(a.C, 2), k / 2);
  }
  return out.expand();
}

ex reduce_all(const ex& p, const std::vector<Angle>& angles) {
  ex out = p.expand();
  for (const auto& a : angles) out = reduce_sine(out, a);
  return out;
}

// The terms of an expanded polynomial.
std::size_t terms(const ex& p) { return GiNaC::is_a<GiNaC::add>(p) ? p.nops() : 1; }

bool polynomial_in_trig(const ex& e, const std::vector<Angle>& angles) {
  return std::all_of(angles.begin(), angles.end(),
                     [&](const Angle& a) { return e.is_polynomial(a.S) && e.is_polynomial(a.C); });
}

}  // namespace

bool has_compound_trig(const ex& e) {
  if (is_trig(e) && !GiNaC::is_a<GiNaC::symbol>(e.op(0)) && !GiNaC::is_a<GiNaC::numeric>(e.op(0))) return true;
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (has_compound_trig(e.op(i))) return true;
  return false;
}

std::optional<ex> trig_canonical(const ex& e, std::size_t max_size) {
  if (GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::symbol>(e)) return e;
  if (expression_size(e) > max_size) return std::nullopt;
  // The angle-sum expansion can multiply the size (sin of a sum of k terms has 2^(k−1) products):
  // the bound applies to what is expanded too, not only to the input.
  const ex expanded = expand_trig(e);
  if (expression_size(expanded) > max_size) return std::nullopt;
  std::vector<Angle> angles;
  collect_angles(expanded, angles);
  std::sort(angles.begin(), angles.end(), [](const Angle& a, const Angle& b) { return a.text < b.text; });
  ToSymbols to_symbols(angles);
  const ex nd = GiNaC::normal(to_symbols(expanded)).numer_denom();
  ex numerator = nd.op(0).expand(), denominator = nd.op(1).expand();
  if (expression_size(numerator) + expression_size(denominator) > 4 * max_size) return std::nullopt;
  if (!polynomial_in_trig(numerator, angles) || !polynomial_in_trig(denominator, angles)) return std::nullopt;
  numerator = reduce_all(numerator, angles);
  denominator = reduce_all(denominator, angles);
  // Clear the denominator of each S by its conjugate: (a + bS)(a − bS) = a² − b²(1 − C²).
  for (const auto& a : angles) {
    if (!denominator.has(a.S)) continue;
    const ex lead = denominator.coeff(a.S, 0), slope = denominator.coeff(a.S, 1);
    // Refused before the product is expanded: its terms are at most the factors' terms multiplied.
    if (terms(numerator) * (terms(lead) + terms(slope)) > max_size ||
        terms(lead) * terms(lead) + terms(slope) * terms(slope) > max_size)
      return std::nullopt;
    numerator = reduce_all(numerator * (lead - slope * a.S), angles);
    denominator = reduce_all(lead * lead - slope * slope * (1 - GiNaC::pow(a.C, 2)), angles);
    if (expression_size(numerator) > 4 * max_size) return std::nullopt;
  }
  if (denominator.is_zero()) return std::nullopt;
  // Common factors (free of every S, as the denominator is) leave the numerator linear in each S.
  const ex reduced = GiNaC::normal(numerator / denominator).numer_denom();
  numerator = reduce_all(reduced.op(0), angles);
  denominator = reduced.op(1).expand();
  GiNaC::exmap back;
  for (const auto& a : angles) {
    back[a.S] = GiNaC::sin(a.angle);
    back[a.C] = GiNaC::cos(a.angle);
  }
  const ex form = (numerator / denominator).subs(back, GiNaC::subs_options::no_pattern);
  if (!is_zero_exactly(form - e)) return std::nullopt;
  return form;
}

std::optional<ex> free_of(const ex& e, const ex& x) {
  if (!e.has(x)) return e;
  const auto form = trig_canonical(e);
  if (form && !form->has(x)) return form;
  return std::nullopt;
}

bool may_depend_on(const ex& e, const ex& x) { return !free_of(e, x); }

}  // namespace pcdgen
