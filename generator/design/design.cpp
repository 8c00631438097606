#include "design/design.hpp"

namespace pcdgen {
namespace {

// Every critical point of ϕs lies on every switching manifold; one inside the band of the
// separation problem makes its true minimum 0. The lowest listed one is named. (The report lists
// at most 20 points, minima first, so a band whose only critical points were left out of the list
// gets no verdict: the check can miss, never invent, a meeting.)
void mark_critical_meeting(const NavigationAnalysis& navigation, SeparationDistance& s) {
  if (!s.evaluated) return;
  for (const NavigationCriticalPoint& p : navigation.points) {
    if (p.phi < s.delta_o || p.phi > s.phi_max || (s.meets_at_critical_point && p.phi >= s.critical_phi)) continue;
    s.meets_at_critical_point = true;
    s.critical_point = Eigen::Map<const Eigen::VectorXd>(p.s.data(), static_cast<Eigen::Index>(p.s.size()));
    s.critical_phi = p.phi;
    s.critical_kind = p.kind;
  }
}

}  // namespace

Design design_system(const Model& model, const Decomposition& d, const ControlTerms& terms,
                     const DesignOptions& options, const NavigationAnalysis* navigation) {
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
    if (model.control.obstacles) {
      const NavigationAnalysis searched = navigation ? NavigationAnalysis{} : analyse_navigation(model);
      const NavigationAnalysis& critical = navigation ? *navigation : searched;
      mark_critical_meeting(critical, out.separation_spec);
      mark_critical_meeting(critical, out.separation_design);
    }
  } else {
    out.separation_spec.reason = out.separation_design.reason = "not requested";
  }
  return out;
}

}  // namespace pcdgen
