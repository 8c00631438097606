#include "cli/pipeline.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <optional>
#include <utility>

#include "analysis/front_half.hpp"
#include "analysis/gramian.hpp"
#include "design/design.hpp"
#include "emit/system_emitter.hpp"
#include "emit/template_renderer.hpp"
#include "io/budget.hpp"
#include "pcdgen/version.hpp"
#include "sim/clearance.hpp"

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

FrontHalfOptions generation_options(bool allow_geometric_phase, bool allow_degenerate_basis) {
  FrontHalfOptions front_options;
  front_options.allow_geometric_phase = allow_geometric_phase;
  // Generated controllers divide by Hs = DsᵀM1Ds: a basis that degenerates inside the bounds
  // would make them blow up there, although the robot itself is regular.
  front_options.require_basis = !allow_degenerate_basis;
  return front_options;
}

Generated generated_from(FrontHalf front, const std::string& spec_path, const EmitChoices& choices) {
  Generated g;
  g.model = std::move(front.model);
  g.decomposition = std::move(front.decomposition);
  g.control = std::move(front.control);
  {
    const budget::Phase phase("design (separation distance)");
    g.control.thresholds = pbsc_thresholds(g.model, g.decomposition, g.control);
  }
  g.spec_hash = front.spec.content_hash;  // of the bytes that were parsed (the spec is read once)
  const budget::Phase phase("emission");
  // The stamp names the spec by file name only, so output does not depend on the working directory.
  const EmitOptions options{std::filesystem::path(spec_path).filename().string(), g.spec_hash, choices};
  g.files = emit_system(g.model, g.decomposition, g.control, options);
  return g;
}

}  // namespace

Generated generate_system(const std::string& spec_path, bool allow_geometric_phase, const EmitChoices& choices,
                          bool allow_degenerate_basis) {
  return generated_from(front_half(spec_path, generation_options(allow_geometric_phase, allow_degenerate_basis)),
                        spec_path, choices);
}

Generated generate_system_of_text(const std::string& text, const std::string& spec_path) {
  return generated_from(front_half_of_text(text, spec_path, generation_options(false, false)), spec_path, {});
}

kainjow::mustache::data simulator_main_stamp(const Generated& g) {
  kainjow::mustache::data data;
  data.set("version", PCDGEN_VERSION);
  data.set("system", g.model.system);
  data.set("spec_hash", g.spec_hash);
  return data;
}

std::string simulator_main_source(const Generated& g) {
  kainjow::mustache::data data = simulator_main_stamp(g);
  // The section's tags are the template's whether or not the spec has obstacles.
  std::set<std::string> tags = obstacle_table_tags();
  tags.insert({"version", "system", "spec_hash"});
  if (g.model.control.obstacles)
    data.set("obstacles", kainjow::mustache::list{obstacle_tables(*g.model.control.obstacles)});
  else
    data.set("obstacles", false);
  return render_template("simulate_main.cpp.mustache", data, tags);
}

}  // namespace pcdgen::cli
