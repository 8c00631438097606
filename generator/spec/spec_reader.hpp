#pragma once
// YAML spec file -> Spec. Validates the *shape* of the file (known keys, types, names, counts);
// the meaning of expressions is checked later, when the model is built.
#include <string>

#include "spec/spec.hpp"

namespace pcdgen {

// Throws SpecError (file:line:col) on any problem. `path` is used for messages and to read.
Spec read_spec_file(const std::string& path);
// Same, from text already in memory (tests); `file` names it in messages.
Spec read_spec_text(const std::string& text, const std::string& file);

// A spec name must be a plain identifier that is safe to use in C++, Python/sympy and our
// generated code: [A-Za-z][A-Za-z0-9_]*, not a keyword or reserved word. Returns "" or the reason.
std::string name_problem(const std::string& name);

}  // namespace pcdgen
