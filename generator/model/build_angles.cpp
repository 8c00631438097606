// Which shape coordinates are angles: compared modulo 2π with their targets and switching values,
// unwrapped from measured poses, refused outside their bounds modulo 2π. That is sound only where
// the dynamics are 2π-periodic in the coordinate, so a declared angle (coordinates.angles) must
// enter M, As, τ and V only through sin and cos of integer multiples of it; without a declaration
// a coordinate is an angle when it does, and M or As depends on it (a free rotor that appears
// nowhere is a length unless declared). Decided on the agent template and stacked: agents share it.
#include <fmt/format.h>

#include <algorithm>

#include "model/builder.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {
namespace model_building {
namespace {

// sin(k x + c), cos(k x + c) with integer k are 2π-periodic in x; x anywhere else is not.
bool enters_only_through_trig(const ex& e, const ex& x) {
  if (e.is_equal(x)) return false;
  if (!e.has(x)) return true;
  if (GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) || GiNaC::is_the_function<GiNaC::cos_SERIAL>(e)) {
    const ex arg = e.op(0).expand();
    if (!arg.is_polynomial(x) || arg.degree(x) != 1) return false;
    const ex k = arg.coeff(x, 1);
    return GiNaC::is_a<GiNaC::numeric>(k) && GiNaC::ex_to<GiNaC::numeric>(k).is_integer() && !arg.coeff(x, 0).has(x);
  }
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (!enters_only_through_trig(e.op(i), x)) return false;
  return true;
}

struct Entry {
  std::string name;  // "M[1,2]", "As[1,3]", "τ[theta]", "V"
  ex value;
};

}  // namespace

void Builder::find_angles() {
  std::vector<Entry> mechanics;  // M and As: where a coordinate must appear to be inferred an angle
  const unsigned ns = static_cast<unsigned>(t_.s.size()), nt = ns + static_cast<unsigned>(t_.r.size());
  for (unsigned a = 0; a < nt; ++a)
    for (unsigned b = a; b < nt; ++b)
      if (!template_M_(a, b).is_zero()) mechanics.push_back({fmt::format("M[{},{}]", a + 1, b + 1), template_M_(a, b)});
  for (unsigned a = 0; a < template_A_.rows(); ++a)
    for (unsigned b = 0; b < template_A_.cols(); ++b)
      if (!template_A_(a, b).is_zero())
        mechanics.push_back({fmt::format("As[{},{}]", a + 1, b + 1), template_A_(a, b)});
  std::vector<Entry> forces;  // τ and V: they must be periodic too, but need not depend on it
  for (unsigned a = 0; a < nt; ++a)
    if (!template_tau_(a, 0).is_zero())
      forces.push_back({"τ[" + (a < ns ? t_.s[a].name : t_.r[a - ns].name) + "]", template_tau_(a, 0)});
  if (!template_V_.is_zero()) forces.push_back({"V", template_V_});

  std::vector<bool> angle(t_.r.size());
  for (std::size_t j = 0; j < t_.r.size(); ++j) {
    const ex x = t_.r[j].symbol;
    const Entry* aperiodic = nullptr;
    bool appears = false;
    for (const auto* entries : {&mechanics, &forces})
      for (const Entry& e : *entries)
        if (!aperiodic && !enters_only_through_trig(e.value, x)) aperiodic = &e;
    for (const Entry& e : mechanics) appears |= e.value.has(x);
    if (!spec_.angles) {
      angle[j] = !aperiodic && appears;
      continue;
    }
    const auto declared =
        std::find_if(spec_.angles->begin(), spec_.angles->end(), [&](const Name& n) { return n.text == t_.r[j].name; });
    angle[j] = declared != spec_.angles->end();
    if (angle[j] && aperiodic)
      error(declared->where, fmt::format("'{}' is declared an angle (coordinates.angles), but the dynamics are not "
                                         "2π-periodic in it: {} = {} has it outside sin and cos of integer multiples "
                                         "of it; leave it out of 'angles' to treat it as a length",
                                         t_.r[j].name, aperiodic->name, to_text(aperiodic->value)));
  }
  const int copies = std::max(1, spec_.agents.count);
  model_.r_is_angle.clear();
  for (int k = 0; k < copies; ++k) model_.r_is_angle.insert(model_.r_is_angle.end(), angle.begin(), angle.end());
}

}  // namespace model_building
}  // namespace pcdgen
