#pragma once
// The front half of every command: spec file → Spec → Model → Decomposition → ControlTerms
// (read, model, decompose, control terms), each step under its budget phase (io/budget.hpp).
// `analyze`, `design`, `generate` and `simulate` (cli/pipeline) start here, and so do the tests
// and benchmarks that need a system's analysis, so that they all analyse a spec the same way.
#include <string>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "model/model.hpp"
#include "spec/spec.hpp"

namespace pcdgen {

struct FrontHalfOptions {
  DecompositionOptions decomposition;
  // false: stop after the decomposition. `analyze` reports systems that can have no controllers
  // and derives the control terms only for its suggested design.
  bool control_terms = true;
  bool allow_geometric_phase = false;  // derive the control terms even when β ≠ 0
  // Refuse a Ds not proved a basis on the bounds, before the control terms: generated controllers
  // divide by Hs = DsᵀM1Ds, which degenerates there although the robot is regular. The message
  // names `generate`'s --allow-degenerate-basis, the one way to turn the check off.
  bool require_basis = false;

  // read, model, decompose: the analysis alone, control terms left empty.
  static FrontHalfOptions analysis(const DecompositionOptions& decomposition = {}) {
    FrontHalfOptions o;
    o.decomposition = decomposition;
    o.control_terms = false;
    return o;
  }
};

struct FrontHalf {
  Spec spec;  // as read: its source bytes and their content hash stamp reports and generated code
  Model model;
  Decomposition decomposition;
  ControlTerms control;  // empty unless options.control_terms
};

// Throws SpecError / SpecErrors (file:line:col) for a spec that cannot be read, modelled,
// decomposed or controlled.
FrontHalf front_half(const std::string& spec_path, const FrontHalfOptions& options = {});
// The same for a spec given as text (`file` names it in diagnostics).
FrontHalf front_half_of_text(const std::string& text, const std::string& file, const FrontHalfOptions& options = {});

}  // namespace pcdgen
