#pragma once
// spec file -> model -> decomposition -> control terms (analysis/front_half.hpp) -> the controller
// plan (the uncertainty structure, Theorem 3's thresholds with D from the spec or Ipopt) -> emitted
// sources: what `generate`, `simulate` and `tune` share.
#include <kainjow/mustache.hpp>

#include <string>

#include "analysis/controller_plan.hpp"
#include "analysis/decomposition.hpp"
#include "emit/output.hpp"
#include "emit/system_emitter.hpp"
#include "model/model.hpp"

namespace pcdgen::cli {

struct Generated {
  Model model;
  Decomposition decomposition;
  ControllerPlan plan;  // what the sources were emitted from
  EmittedFiles files;
  std::string spec_hash;
};

Generated generate_system(const std::string& spec_path, bool allow_geometric_phase = false,
                          const EmitChoices& choices = {}, bool allow_degenerate_basis = false);
// The same for a spec given as text (`spec_path` names it in diagnostics and the stamp, and
// relative paths in it are its directory's): `tune` generates a spec with another switching set.
Generated generate_system_of_text(const std::string& text, const std::string& spec_path);

// The stamp of every simulator main (templates/simulate_*main.cpp.mustache): version, system,
// spec hash.
kainjow::mustache::data simulator_main_stamp(const Generated& g);
// The built-in plant's simulator main (templates/simulate_main.cpp.mustache): the stamp, and the
// spec's obstacles as tables for the Monte Carlo's clearance (sim/clearance.hpp).
std::string simulator_main_source(const Generated& g);

}  // namespace pcdgen::cli
