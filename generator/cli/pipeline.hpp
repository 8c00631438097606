#pragma once
// spec file -> model -> decomposition -> control terms (analysis/front_half.hpp) -> Theorem 3's
// thresholds -> emitted sources: what `generate` and `simulate` share.
#include <string>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "emit/output.hpp"
#include "emit/system_emitter.hpp"
#include "model/model.hpp"

namespace pcdgen::cli {

struct Generated {
  Model model;
  Decomposition decomposition;
  ControlTerms control;
  EmittedFiles files;
  std::string spec_hash;
};

Generated generate_system(const std::string& spec_path, bool allow_geometric_phase = false,
                          const EmitChoices& choices = {}, bool allow_degenerate_basis = false);

}  // namespace pcdgen::cli
