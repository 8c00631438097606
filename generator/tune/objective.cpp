#include "tune/objective.hpp"

#include <algorithm>
#include <cmath>

namespace pcdgen {

double t_stop_quantile(const Rollouts& r, double quantile) {
  std::vector<double> t;
  for (const RunOutcome& o : r.runs) t.push_back(o.stopped && std::isfinite(o.t_stop) ? o.t_stop : r.t_final);
  if (t.empty()) return r.t_final;
  std::sort(t.begin(), t.end());
  const auto rank = static_cast<std::size_t>(std::ceil(quantile * static_cast<double>(t.size())));
  return t[std::clamp<std::size_t>(rank, 1, t.size()) - 1];
}

const std::vector<Constraint>& constraint_table() {
  static const std::vector<Constraint> table = {
      {"samples_at_limit", "the largest fraction of one run's samples with a command at its actuator limit", false,
       false,
       [](const Certification&, const Rollouts& r, const ConstraintLimits& l) {
         double worst = 0;
         for (const RunOutcome& o : r.runs) worst = std::max(worst, o.limited_fraction);
         return ConstraintCheck{"samples_at_limit", worst, l.max_limited_fraction, worst <= l.max_limited_fraction};
       }},
      {"samples_beyond_traction", "the largest fraction of one run's samples at which a contact needed more than μN",
       false, true,
       [](const Certification&, const Rollouts& r, const ConstraintLimits& l) {
         double worst = 0;
         for (const RunOutcome& o : r.runs) worst = std::max(worst, o.traction_fraction);
         return ConstraintCheck{"samples_beyond_traction", worst, l.max_traction_fraction,
                                worst <= l.max_traction_fraction};
       }},
      {"stop_level", "the stop level the simulator used over c × the spec's (1: the spec's certified set)", false,
       false,
       [](const Certification& c, const Rollouts& r, const ConstraintLimits&) {
         const double ratio = r.stop_phi / (c.potential_scale * c.spec_stop_phi);
         return ConstraintCheck{"stop_level", ratio, 1, std::abs(ratio - 1) <= 1e-12};
       }},
      {"ends_in_stop_set", "the fraction of runs that stopped but ended with ϕs above the stop level", false, false,
       [](const Certification&, const Rollouts& r, const ConstraintLimits&) {
         int outside = 0;
         for (const RunOutcome& o : r.runs) outside += o.stopped && !(o.phi_s_final <= r.stop_phi) ? 1 : 0;
         const double fraction = r.runs.empty() ? 0.0 : outside / static_cast<double>(r.runs.size());
         return ConstraintCheck{"ends_in_stop_set", fraction, 0, outside == 0};
       }},
      {"strips_apart", "Theorem 3, (28): D − 2δm, which must be > 0", true, false,
       [](const Certification& c, const Rollouts&, const ConstraintLimits&) {
         return ConstraintCheck{"strips_apart", c.separation, 0, c.separation > 0 && c.delta_m > 0};
       }},
      {"eps_v_below_bound", "εv over εv*' of Lemma 2's argument, which must be < 1", true, false,
       [](const Certification& c, const Rollouts&, const ConstraintLimits&) {
         const double ratio = c.eps_v / c.eps_v_bound;
         return ConstraintCheck{"eps_v_below_bound", ratio, 1, ratio < 1};
       }},
  };
  return table;
}

std::vector<ConstraintCheck> check_constraints(const std::string& controller, const Certification& c, const Rollouts& r,
                                               const ConstraintLimits& limits) {
  std::vector<ConstraintCheck> out;
  for (const Constraint& k : constraint_table())
    if ((!k.pbsc_only || controller == "pbsc") && (!k.traction_only || r.has_traction()))
      out.push_back(k.check(c, r, limits));
  return out;
}

}  // namespace pcdgen
