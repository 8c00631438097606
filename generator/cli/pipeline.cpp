#include "cli/pipeline.hpp"

#include <filesystem>

#include "emit/system_emitter.hpp"
#include "spec/diagnostic.hpp"
#include "io/content_hash.hpp"
#include "model/build_model.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen::cli {

Generated generate_system(const std::string& spec_path, bool allow_geometric_phase, bool factorised_allocation,
                          bool allow_degenerate_basis) {
  Generated g;
  g.model = build_model(read_spec_file(spec_path));
  g.decomposition = decompose(g.model);
  // Generated controllers divide by Hs = DsᵀM1Ds: a basis that degenerates inside the bounds
  // would make them blow up there, although the robot itself is regular.
  if (const Truth valid = g.decomposition.basis_valid(); valid != Truth::yes && !allow_degenerate_basis)
    throw SpecError(g.model.constraint_where.empty() ? SourceLocation{g.model.file, 1, 1} : g.model.constraint_where[0],
                    valid == Truth::no ? "the null-space basis Ds loses rank inside the bounds where As does not (see the "
                                    "basis-degeneracy set in the analysis report); --allow-degenerate-basis generates anyway"
                                  : "Ds is not proved to be a basis on the bounds (see the analysis report); "
                                    "--allow-degenerate-basis generates anyway");
  g.control = derive_control_terms(g.model, g.decomposition, allow_geometric_phase);
  g.spec_hash = file_hash(spec_path);
  // The stamp names the spec by file name only, so output does not depend on the working directory.
  const EmitOptions options{std::filesystem::path(spec_path).filename().string(), g.spec_hash, factorised_allocation};
  g.files = emit_system(g.model, g.decomposition, g.control, options);
  return g;
}

}  // namespace pcdgen::cli
