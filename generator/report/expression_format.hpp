#pragma once
// How expressions appear in reports. JSON uses sympy-parsable syntax (`**`, sin/cos/tan/exp/
// log/sqrt, `pi`); Markdown uses GiNaC's compact math syntax (`^`).
#include <ginac/ginac.h>

#include <nlohmann/json.hpp>
#include <string>

namespace pcdgen {

std::string sympy_text(const GiNaC::ex& e);
std::string math_text(const GiNaC::ex& e);
// A matrix as a list of rows of sympy strings.
nlohmann::json matrix_json(const GiNaC::matrix& m);

}  // namespace pcdgen
