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

// The separation D of the spec's switching manifolds when the spec does not give it: Ipopt's (as
// `pcdgen design` computes it), rounded to 6 significant digits so that the generated text does
// not depend on the last bits of an optimiser's answer.
SeparationEstimate ipopt_separation(const Model& model, const Decomposition& d, const ControlTerms& c) {
  const budget::Phase phase("design (separation distance)");
  DesignOptions options;
  options.profile = false;
  const SeparationDistance sep = separation_distance(model, d, c, spec_switching_points(model), options);
  SeparationEstimate e;
  if (!sep.evaluated) {
    e.reason = sep.reason;
    return e;
  }
  e.found = true;
  e.D = std::stod(fmt::format("{:.6g}", sep.D));
  e.source = fmt::format("computed by Ipopt (min over s on G_σ with δo ≤ ϕs ≤ ϕs(s0), {} of {} starts converged)",
                         sep.solver.converged, sep.solver.starts);
  return e;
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
  std::optional<budget::Phase> phase(std::in_place, "controller plan");
  ControllerPlan plan = plan_controllers(front.model, front.decomposition, std::move(front.control), ipopt_separation);
  phase.emplace("emission");
  // The stamp names the spec by file name only, so output does not depend on the working directory.
  // The spec's hash is of the bytes that were parsed (the spec is read once).
  const EmitOptions options{std::filesystem::path(spec_path).filename().string(), front.spec.content_hash, choices};
  EmittedFiles files = emit_system(front.model, front.decomposition, plan, options);
  return Generated{std::move(front.model), std::move(front.decomposition), std::move(plan), std::move(files),
                   front.spec.content_hash};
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
