#pragma once
// How expressions appear in reports. JSON uses sympy-parsable syntax (`**`, sin/cos/tan/exp/
// log/sqrt, `pi`); Markdown uses GiNaC's compact math syntax (`^`). Verdicts in Markdown tables
// are "yes", or in bold "**no**" and "**not decided**", so that a failure stands out.
#include <ginac/ginac.h>

#include <nlohmann/json.hpp>
#include <string>

#include "analysis/decomposition.hpp"  // Truth

namespace pcdgen {

std::string sympy_text(const GiNaC::ex& e);
std::string math_text(const GiNaC::ex& e);
// A matrix as a list of rows of sympy strings.
nlohmann::json matrix_json(const GiNaC::matrix& m);

const char* verdict_mark(bool ok);
const char* verdict_mark(Truth t);

}  // namespace pcdgen
