#include "design/design.hpp"

namespace pcdgen {

Design design_system(const Model& model, const Decomposition& d, const ControlTerms& terms,
                     const DesignOptions& options) {
  Design out;
  out.switching = design_switching_set(model, d, options);
  if (options.profile)
    out.profile = design_profile(model, d, options);
  else
    out.profile.reason = "not requested";
  if (options.separation) {
    const auto spec_points = spec_switching_points(model);
    if (spec_points.empty())
      out.separation_spec.reason = "the spec has no PBSC switching set";
    else
      out.separation_spec = separation_distance(model, d, terms, spec_points, options);
    out.separation_spec.of = "spec";
    if (out.switching.evaluated) {
      out.separation_design = separation_distance(model, d, terms, out.switching.points, options);
    } else {
      out.separation_design.reason = "no designed switching set";
    }
    out.separation_design.of = "design";
  } else {
    out.separation_spec.reason = out.separation_design.reason = "not requested";
  }
  return out;
}

}  // namespace pcdgen
