#include "emit/stored_patterns.hpp"

#include <stdexcept>

#include "symbolic/simplify.hpp"

namespace pcdgen {

Pattern pattern_of(const GiNaC::matrix& m) {
  Pattern out;
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j)
      if (!is_zero_exactly(m(i, j))) out.emplace_back(i, j);
  return out;
}

bool is_diagonal(const GiNaC::matrix& m) {
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j)
      if (i != j && !is_zero_exactly(m(i, j))) return false;
  return true;
}

StoredPatterns::StoredPatterns(const Model& model, const Decomposition& d, const ControlTerms& c)
    : matrices{{"As", &model.constraint_s},
               {"Ds", &d.Ds},
               {"beta", &d.beta},
               {"S", &d.S},
               {"Hs", &d.Hs},
               {"Qs", &d.Qs},
               {"Qsr", &d.Qsr},
               {"Qrs", &d.Qrs},
               {"Qr", &d.Qr},
               {"Hr", &d.Hr},
               {"B", &c.B},
               {"hess_phi", &c.hess_phi},
               {"StB", &c.StB}} {
  for (const auto& [name, m] : matrices)
    of[name] = name == "hess_phi" && c.hess_phi_pattern ? *c.hess_phi_pattern : pattern_of(*m);
}

const GiNaC::matrix& StoredPatterns::matrix_named(const std::string& name) const {
  for (const auto& entry : matrices)
    if (entry.first == name) return *entry.second;
  throw std::logic_error("no stored matrix named " + name);
}

}  // namespace pcdgen
