#include "analysis/trig_polynomial.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {

using GiNaC::ex;

GiNaC::numeric decimal_rational(double v) {
  // fmt's "{}" is the shortest text that reads back as v; parse it as an exact decimal.
  std::string text = fmt::format("{}", v);
  GiNaC::numeric sign = 1;
  if (!text.empty() && text[0] == '-') sign = -1, text.erase(0, 1);
  long exponent = 0;
  if (const auto e = text.find_first_of("eE"); e != std::string::npos) {
    exponent = std::stol(text.substr(e + 1));
    text.erase(e);
  }
  if (const auto dot = text.find('.'); dot != std::string::npos) {
    exponent -= static_cast<long>(text.size() - dot - 1);
    text.erase(dot, 1);
  }
  GiNaC::numeric mantissa(text.c_str());
  return sign * mantissa * GiNaC::pow(GiNaC::numeric(10), GiNaC::numeric(exponent));
}

TrigRing::TrigRing(const Model& model, const std::vector<unsigned>& shape) : model_(model), shape_(shape) {
  for (const auto& p : model.parameters) parameters_[p.name.symbol] = decimal_rational(p.value);
  for (const auto& g : model.control.gains) parameters_[g.name.symbol] = decimal_rational(g.value);
  for (unsigned k = 0; k < shape.size(); ++k) {
    plain_.emplace_back(fmt::format("x{}", k + 1));
    sine_.emplace_back(fmt::format("S{}", k + 1));
    cosine_.emplace_back(fmt::format("C{}", k + 1));
  }
  used_plain_.assign(shape.size(), false);
  used_angle_.assign(shape.size(), false);
}

GiNaC::ex TrigRing::to_polynomial(const GiNaC::ex& e, std::string& why) {
  if (!why.empty()) return 0;
  if (GiNaC::is_a<GiNaC::numeric>(e)) {
    if (!GiNaC::ex_to<GiNaC::numeric>(e).is_rational()) why = "an inexact number (" + to_text(e) + ")";
    return e;
  }
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    for (unsigned k = 0; k < shape_.size(); ++k)
      if (e.is_equal(model_.r[shape_[k]].symbol)) {
        used_plain_[k] = true;
        return plain_[k];
      }
    why = "a symbol that is neither a shape coordinate nor a parameter (" + to_text(e) + ")";
    return 0;
  }
  if (GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) || GiNaC::is_the_function<GiNaC::cos_SERIAL>(e)) {
    for (unsigned k = 0; k < shape_.size(); ++k)
      if (e.op(0).is_equal(model_.r[shape_[k]].symbol)) {
        used_angle_[k] = true;
        return GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) ? sine_[k] : cosine_[k];
      }
    why = "sin/cos of something other than a shape coordinate (" + to_text(e) + ")";
    return 0;
  }
  if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) {
    GiNaC::exvector ops;
    for (std::size_t i = 0; i < e.nops(); ++i) ops.push_back(to_polynomial(e.op(i), why));
    return GiNaC::is_a<GiNaC::add>(e) ? ex(GiNaC::add(ops)) : ex(GiNaC::mul(ops));
  }
  if (GiNaC::is_a<GiNaC::power>(e) && GiNaC::is_a<GiNaC::numeric>(e.op(1)) &&
      GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_integer()) {
    const GiNaC::numeric k = GiNaC::ex_to<GiNaC::numeric>(e.op(1));
    if (abs(k) > 64) {
      why = "a power above 64 (" + to_text(e) + ")";
      return 0;
    }
    return GiNaC::pow(to_polynomial(e.op(0), why), e.op(1));
  }
  why = "a function or power that is not polynomial in the coordinates, sin and cos (" + to_text(e) + ")";
  return 0;
}

std::optional<TrigRing::Fraction> TrigRing::to_ring(const GiNaC::ex& e, std::string& why) {
  why.clear();
  const GiNaC::ex expanded = expand_trig(e.subs(parameters_));
  const GiNaC::ex p = to_polynomial(expanded, why);
  if (!why.empty()) return std::nullopt;
  const GiNaC::ex nd = GiNaC::normal(p).numer_denom();
  return Fraction{nd.op(0).expand(), nd.op(1).expand()};
}

GiNaC::ex TrigRing::to_spec(const GiNaC::ex& p) const {
  GiNaC::exmap back;
  for (unsigned k = 0; k < shape_.size(); ++k) {
    const GiNaC::ex& q = model_.r[shape_[k]].symbol;
    back[plain_[k]] = q;
    back[sine_[k]] = GiNaC::sin(q);
    back[cosine_[k]] = GiNaC::cos(q);
  }
  return p.subs(back);
}

std::vector<RingVariable> TrigRing::variables() const {
  std::vector<RingVariable> out;
  for (unsigned k = 0; k < shape_.size(); ++k)
    if (used_plain_[k]) {
      RingVariable v;
      v.symbol = plain_[k];
      v.coordinate = model_.r[shape_[k]].symbol;
      v.name = model_.r[shape_[k]].name;
      std::tie(v.lower, v.upper) = model_.r_bounds[shape_[k]];
      v.bounded = model_.r_bounded[shape_[k]];
      v.angle = k;
      v.mixed = used_angle_[k];
      out.push_back(v);
    }
  for (unsigned k = 0; k < shape_.size(); ++k)
    if (used_angle_[k])
      for (auto kind : {RingVariable::Kind::sine, RingVariable::Kind::cosine}) {
        RingVariable v;
        v.symbol = kind == RingVariable::Kind::sine ? sine_[k] : cosine_[k];
        v.coordinate = model_.r[shape_[k]].symbol;
        v.name = model_.r[shape_[k]].name;
        v.kind = kind;
        v.angle = k;
        v.mixed = used_plain_[k];
        std::tie(v.lower, v.upper) = model_.r_bounds[shape_[k]];
        v.bounded = model_.r_bounded[shape_[k]];
        out.push_back(v);
      }
  return out;
}

std::vector<GiNaC::ex> TrigRing::circle_relations() const {
  std::vector<GiNaC::ex> out;
  for (unsigned k = 0; k < shape_.size(); ++k)
    if (used_angle_[k]) out.push_back(GiNaC::pow(sine_[k], 2) + GiNaC::pow(cosine_[k], 2) - 1);
  return out;
}

bool TrigRing::has_mixed() const {
  for (unsigned k = 0; k < shape_.size(); ++k)
    if (used_plain_[k] && used_angle_[k]) return true;
  return false;
}

GiNaC::symtab TrigRing::symbol_table() const {
  GiNaC::symtab table;
  for (unsigned k = 0; k < shape_.size(); ++k) {
    table[plain_[k].get_name()] = plain_[k];
    table[sine_[k].get_name()] = sine_[k];
    table[cosine_[k].get_name()] = cosine_[k];
  }
  return table;
}

}  // namespace pcdgen
