#pragma once
// A model's symbols by their spec names, for tests that compare derived terms with closed forms.
#include <gtest/gtest.h>

#include <string>

#include "model/model.hpp"

namespace pcdgen::test {

inline GiNaC::ex parameter_symbol(const Model& m, const std::string& name) {
  for (const auto& p : m.parameters)
    if (p.name.name == name) return p.name.symbol;
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

}  // namespace pcdgen::test
