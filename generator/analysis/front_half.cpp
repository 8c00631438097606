#include "analysis/front_half.hpp"

#include <utility>

#include "io/budget.hpp"
#include "model/build_model.hpp"
#include "spec/diagnostic.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen {
namespace {

// Everything after reading: the steps every caller shares, in the pipeline's order.
FrontHalf from_spec(Spec spec, const FrontHalfOptions& options) {
  FrontHalf f;
  f.spec = std::move(spec);
  {
    const budget::Phase phase("model");
    f.model = build_model(f.spec);
  }
  {
    const budget::Phase phase("decomposition");
    f.decomposition = decompose(f.model, options.decomposition);
  }
  if (options.require_basis) {
    if (const Truth valid = f.decomposition.basis_valid(); valid != Truth::yes)
      throw SpecError(
          f.model.constraint_where.empty() ? SourceLocation{f.model.file, 1, 1} : f.model.constraint_where[0],
          valid == Truth::no ? "the null-space basis Ds loses rank inside the bounds where As does not (see the "
                               "basis-degeneracy set in the analysis report); --allow-degenerate-basis generates anyway"
                             : "Ds is not proved to be a basis on the bounds (see the analysis report); "
                               "--allow-degenerate-basis generates anyway");
  }
  if (options.control_terms) {
    const budget::Phase phase("control terms");
    f.control = derive_control_terms(f.model, f.decomposition, options.allow_geometric_phase);
  }
  return f;
}

}  // namespace

FrontHalf front_half(const std::string& spec_path, const FrontHalfOptions& options) {
  Spec spec;
  {
    const budget::Phase phase("reading");
    spec = read_spec_file(spec_path);
  }
  return from_spec(std::move(spec), options);
}

FrontHalf front_half_of_text(const std::string& text, const std::string& file, const FrontHalfOptions& options) {
  Spec spec;
  {
    const budget::Phase phase("reading");
    spec = read_spec_text(text, file);
  }
  return from_spec(std::move(spec), options);
}

}  // namespace pcdgen
