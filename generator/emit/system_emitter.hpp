#pragma once
// Model + decomposition + controller plan -> the generated sources of one system. All decisions
// are made here in C++; the templates receive flat data (names, numbers, rendered bodies).
#include <string>

#include "analysis/controller_plan.hpp"
#include "analysis/decomposition.hpp"
#include "emit/emit_choices.hpp"
#include "emit/output.hpp"
#include "model/model.hpp"
#include "pcdgen/version.hpp"

namespace pcdgen {

inline constexpr int kRuntimeVersion = PCDGEN_RUNTIME_VERSION;

struct EmitOptions {
  std::string spec_file;  // as it should appear in the stamp (relative, for reproducibility)
  std::string spec_hash;
  EmitChoices choices;
};

// Files: "<system>/<system>.hpp".
EmittedFiles emit_system(const Model& model, const Decomposition& d, const ControllerPlan& plan,
                         const EmitOptions& options);

// Comment text from a spec (units, descriptions) reduced to characters that are inert in a
// C++ line comment: no backslash (line splice), no newline, printable ASCII only.
std::string comment_safe(const std::string& text);

}  // namespace pcdgen
