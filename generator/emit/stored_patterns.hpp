#pragma once
// The matrices the generated header stores by their patterns (pcdgen::PatternMatrix): the entries
// not identically zero (exact zero test), row-major, by the name the header gives each matrix.
#include <ginac/ginac.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "model/model.hpp"

namespace pcdgen {

using Pattern = std::vector<std::pair<unsigned, unsigned>>;

Pattern pattern_of(const GiNaC::matrix& m);

// No entry off the diagonal (exact zero test).
bool is_diagonal(const GiNaC::matrix& m);

struct StoredPatterns {
  std::vector<std::pair<std::string, const GiNaC::matrix*>> matrices;  // in the header's order
  std::map<std::string, Pattern> of;

  StoredPatterns(const Model& model, const Decomposition& d, const ControlTerms& c);
  const Pattern& operator[](const std::string& name) const { return of.at(name); }
  const GiNaC::matrix& matrix_named(const std::string& name) const;
};

}  // namespace pcdgen
