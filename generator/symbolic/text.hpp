#pragma once
// An expression in GiNaC's own notation, for messages and claim details (reports use
// report/expression_format.hpp). Sums and products print in canonical order (canonical_order.hpp),
// so the text does not depend on GiNaC's hash order.
#include <ginac/ginac.h>

#include <string>

#include "symbolic/canonical_order.hpp"

namespace pcdgen {

inline std::string to_text(const GiNaC::ex& e) { return canonical_text(e, TextStyle::math); }

}  // namespace pcdgen
