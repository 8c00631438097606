#include "report/expression_format.hpp"

#include "symbolic/canonical_order.hpp"

namespace pcdgen {
namespace {

// sympy spells π `pi`; user names can never be `pi` (reserved), so a symbol of that name is safe.
const GiNaC::symbol& pi_symbol() {
  static const GiNaC::symbol pi("pi");
  return pi;
}

}  // namespace

std::string sympy_text(const GiNaC::ex& e) {
  return canonical_text(e.subs(GiNaC::Pi == pi_symbol()), TextStyle::python);
}

std::string math_text(const GiNaC::ex& e) { return canonical_text(e.subs(GiNaC::Pi == pi_symbol()), TextStyle::math); }

nlohmann::json matrix_json(const GiNaC::matrix& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (unsigned i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (unsigned j = 0; j < m.cols(); ++j) row.push_back(sympy_text(m(i, j)));
    rows.push_back(std::move(row));
  }
  return rows;
}

const char* verdict_mark(bool ok) { return ok ? "yes" : "**no**"; }
const char* verdict_mark(Truth t) { return t == Truth::yes ? "yes" : t == Truth::no ? "**no**" : "**not decided**"; }

}  // namespace pcdgen
