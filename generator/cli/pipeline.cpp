#include "cli/pipeline.hpp"

#include <filesystem>

#include "emit/system_emitter.hpp"
#include "io/content_hash.hpp"
#include "model/build_model.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen::cli {

Generated generate_system(const std::string& spec_path, bool allow_geometric_phase, bool factorised_allocation) {
  Generated g;
  g.model = build_model(read_spec_file(spec_path));
  g.decomposition = decompose(g.model);
  g.control = derive_control_terms(g.model, g.decomposition, allow_geometric_phase);
  g.spec_hash = file_hash(spec_path);
  // The stamp names the spec by file name only, so output does not depend on the working directory.
  const EmitOptions options{std::filesystem::path(spec_path).filename().string(), g.spec_hash, factorised_allocation};
  g.files = emit_system(g.model, g.decomposition, g.control, options);
  return g;
}

}  // namespace pcdgen::cli
