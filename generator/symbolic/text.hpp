#pragma once
// An expression in GiNaC's own notation, for messages and claim details (reports use
// report/expression_format.hpp).
#include <ginac/ginac.h>

#include <sstream>
#include <string>

namespace pcdgen {

inline std::string to_text(const GiNaC::ex& e) {
  std::ostringstream os;
  os << GiNaC::dflt << e;
  return os.str();
}

}  // namespace pcdgen
