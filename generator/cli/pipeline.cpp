#include "cli/pipeline.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <optional>

#include "analysis/gramian.hpp"
#include "design/design.hpp"

#include "emit/system_emitter.hpp"
#include "io/budget.hpp"
#include "model/build_model.hpp"
#include "spec/diagnostic.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen::cli {
namespace {

// Theorem 3's thresholds need the separation D of the spec's switching manifolds: the spec's
// pbsc.separation, or Ipopt's (as `pcdgen design` computes it), rounded to 6 significant digits
// so that the generated text does not depend on the last bits of an optimiser's answer.
std::optional<ThresholdDerivation> pbsc_thresholds(const Model& model, const Decomposition& d, const ControlTerms& c) {
  if (c.switching.size() < 2 || model.control.phi_s.is_zero()) return std::nullopt;
  const double spec_D = c.pbsc_thresholds.value.manifold_separation;
  if (c.pbsc_thresholds.has("separation") && spec_D > 0)
    return switching_thresholds(model, d, c, spec_D, "spec (control.pbsc.separation)");
  DesignOptions options;
  options.profile = false;
  const SeparationDistance sep = separation_distance(model, d, c, spec_switching_points(model), options);
  if (!sep.evaluated) {
    ThresholdDerivation t;
    t.reason = "the separation D could not be computed: " + sep.reason;
    return t;
  }
  const double D = std::stod(fmt::format("{:.6g}", sep.D));
  return switching_thresholds(model, d, c, D,
                              fmt::format("computed by Ipopt (min over s on G_σ with δo ≤ ϕs ≤ ϕs(s0), {} of {} "
                                          "starts converged)",
                                          sep.solver.converged, sep.solver.starts));
}

}  // namespace

Generated generate_system(const std::string& spec_path, bool allow_geometric_phase, bool factorised_allocation,
                          bool allow_degenerate_basis) {
  Generated g;
  Spec spec;
  {
    const budget::Phase phase("reading");
    spec = read_spec_file(spec_path);
  }
  {
    const budget::Phase phase("model");
    g.model = build_model(spec);
  }
  {
    const budget::Phase phase("decomposition");
    g.decomposition = decompose(g.model);
  }
  // Generated controllers divide by Hs = DsᵀM1Ds: a basis that degenerates inside the bounds
  // would make them blow up there, although the robot itself is regular.
  if (const Truth valid = g.decomposition.basis_valid(); valid != Truth::yes && !allow_degenerate_basis)
    throw SpecError(g.model.constraint_where.empty() ? SourceLocation{g.model.file, 1, 1} : g.model.constraint_where[0],
                    valid == Truth::no
                        ? "the null-space basis Ds loses rank inside the bounds where As does not (see the "
                          "basis-degeneracy set in the analysis report); --allow-degenerate-basis generates anyway"
                        : "Ds is not proved to be a basis on the bounds (see the analysis report); "
                          "--allow-degenerate-basis generates anyway");
  {
    const budget::Phase phase("control terms");
    g.control = derive_control_terms(g.model, g.decomposition, allow_geometric_phase);
  }
  {
    const budget::Phase phase("design (separation distance)");
    g.control.thresholds = pbsc_thresholds(g.model, g.decomposition, g.control);
  }
  g.spec_hash = spec.content_hash;  // of the bytes that were parsed (the spec is read once)
  const budget::Phase phase("emission");
  // The stamp names the spec by file name only, so output does not depend on the working directory.
  const EmitOptions options{std::filesystem::path(spec_path).filename().string(), g.spec_hash, factorised_allocation};
  g.files = emit_system(g.model, g.decomposition, g.control, options);
  return g;
}

}  // namespace pcdgen::cli
