#include "analysis/controller_plan.hpp"

#include <utility>

namespace pcdgen {
namespace {

ThresholdDerivation not_derived(std::string reason) {
  ThresholdDerivation t;
  t.reason = std::move(reason);
  return t;
}

// Theorem 3 switches between manifolds: with fewer than two there is nothing to separate, and
// without ϕs there are no manifolds.
ThresholdDerivation plan_thresholds(const Model& model, const Decomposition& d, const ControlTerms& terms,
                                    const SeparationSource& separation) {
  if (terms.switching.size() < 2 || model.control.phi_s.is_zero())
    return not_derived("no switching set of two or more configurations");
  const double spec_D = terms.pbsc_thresholds.value.manifold_separation;
  if (terms.pbsc_thresholds.has("separation") && spec_D > 0)
    return switching_thresholds(model, d, terms, spec_D, "spec (control.pbsc.separation)");
  const SeparationEstimate found = separation(model, d, terms);
  if (!found.found) return not_derived("the separation D could not be computed: " + found.reason);
  return switching_thresholds(model, d, terms, found.D, found.source);
}

}  // namespace

SeparationEstimate no_separation(const Model&, const Decomposition&, const ControlTerms&) {
  SeparationEstimate e;
  e.reason = "no separation source was given";
  return e;
}

SwitchingThresholds ControllerPlan::generated_thresholds() const {
  if (thresholds_.available) return thresholds_.value;
  SwitchingThresholds v = terms_.pbsc_thresholds.value;
  v.separation = v.manifold_separation = v.eps_v_bound = 0;
  return v;
}

ControllerPlan plan_controllers(const Model& model, const Decomposition& d, ControlTerms terms,
                                const SeparationSource& separation) {
  UncertaintyStructure uncertainty = derive_uncertainty(model, d, terms);
  ThresholdDerivation thresholds = plan_thresholds(model, d, terms, separation);
  return ControllerPlan(std::move(terms), std::move(thresholds), std::move(uncertainty));
}

}  // namespace pcdgen
