#pragma once
// Model + decomposition + control terms -> the generated sources of one system. All decisions
// are made here in C++; the templates receive flat data (names, numbers, rendered bodies).
#include <string>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "emit/output.hpp"
#include "model/model.hpp"
#include "pcdgen/version.hpp"

namespace pcdgen {

inline constexpr int kRuntimeVersion = PCDGEN_RUNTIME_VERSION;

// The runtime's general paths instead of what the generator can specialise (for tests of those
// paths, and for a user who wants them).
struct EmitChoices {
  // Solve the allocation (eq. 12) with the runtime's LU/SVD even where SᵀB splits into small
  // square blocks that could be inverted at generation.
  bool factorised_allocation = false;
  // Solve diag(Hs, Hr) v̇ = Sᵀτ − Q v with the runtime's solves even where Hs and Hr are diagonal
  // and diagonal_dynamics() could give v̇ in one body.
  bool solved_dynamics = false;
  // Emit every body of a stacked system unrolled, agent by agent, even where it is proved to be one
  // agent's terms that a loop over the agents can run.
  bool unrolled_agents = false;
};

struct EmitOptions {
  std::string spec_file;  // as it should appear in the stamp (relative, for reproducibility)
  std::string spec_hash;
  EmitChoices choices;
};

// Files: "<system>/<system>.hpp".
EmittedFiles emit_system(const Model& model, const Decomposition& d, const ControlTerms& c, const EmitOptions& options);

// Comment text from a spec (units, descriptions) reduced to characters that are inert in a
// C++ line comment: no backslash (line splice), no newline, printable ASCII only.
std::string comment_safe(const std::string& text);

}  // namespace pcdgen
