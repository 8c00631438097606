#include "model/model.hpp"

#include <algorithm>

namespace pcdgen {

std::vector<GiNaC::ex> Model::q() const {
  std::vector<GiNaC::ex> out;
  for (const auto& c : s) out.push_back(c.symbol);
  for (const auto& c : r) out.push_back(c.symbol);
  return out;
}

std::vector<GiNaC::ex> Model::dq() const {
  std::vector<GiNaC::ex> out;
  for (const auto& c : ds) out.push_back(c.symbol);
  for (const auto& c : dr) out.push_back(c.symbol);
  return out;
}

std::vector<GiNaC::ex> Model::r_symbols() const {
  std::vector<GiNaC::ex> out;
  for (const auto& c : r) out.push_back(c.symbol);
  return out;
}

std::vector<GiNaC::ex> Model::dr_symbols() const {
  std::vector<GiNaC::ex> out;
  for (const auto& c : dr) out.push_back(c.symbol);
  return out;
}

std::string Model::coordinate_name(unsigned i) const { return i < s.size() ? s[i].name : r[i - s.size()].name; }

GiNaC::exmap Model::parameter_values() const {
  GiNaC::exmap values;
  auto rational = [](double v) { return GiNaC::numeric(v); };
  for (const auto& p : parameters) values[p.name.symbol] = rational(p.value);
  for (const auto& g : control.gains) values[g.name.symbol] = rational(g.value);
  return values;
}

void set_uncertain_bounds(ParameterSymbol& p) {
  if (!(p.fraction > 0)) return;
  const double a = p.value * (1 - p.fraction), b = p.value * (1 + p.fraction);
  p.lower = std::min(a, b), p.upper = std::max(a, b);
}

}  // namespace pcdgen
