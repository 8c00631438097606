#include "tune/certification.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pcdgen {

namespace {
std::string argument_number(double v) { return fmt::format("{:.17g}", v); }
}  // namespace

CandidateSettings candidate_settings(const Model& model, const ControllerPlan& plan, const SearchSpace& space,
                                     const std::string& controller, const std::vector<double>& values) {
  CandidateSettings out;
  Certification& c = out.certification;
  const bool pbsc = controller == "pbsc";
  c.spec_stop_phi = (pbsc ? model.control.pbsc.stop : model.control.pbvc.stop).value.phi;
  double stop_scale = 1, bs_scale = 1, delta_m_fraction = -1;
  for (std::size_t i = 0; i < space.size(); ++i) {
    const TuneCoordinate& k = space.coordinates[i];
    const double v = values[i];
    switch (k.kind) {
      case CoordinateKind::scalar_gain:
        out.gains.emplace_back(k.name, v);
        if (k.scales_potential) stop_scale *= v / k.spec;
        break;
      case CoordinateKind::diagonal_gain:
        for (std::size_t e = 0; e < k.entries.size(); ++e)
          out.gains.emplace_back(fmt::format("{}.{}", k.name, e), v * k.entries[e]);
        if (k.name == "bs") bs_scale = v;
        break;
      case CoordinateKind::delta_m:
        delta_m_fraction = v;
        break;
    }
  }
  c.potential_scale = stop_scale;
  c.stop_phi = stop_scale * c.spec_stop_phi;
  if (!(c.stop_phi > 0) || !std::isfinite(c.stop_phi)) {
    c.reason = "the scaled stop level is not a positive number";
    return out;
  }
  for (const auto& [name, v] : out.gains)
    out.arguments.insert(out.arguments.end(), {"--gain", name + "=" + argument_number(v)});
  out.arguments.insert(out.arguments.end(), {"--stop-phi", argument_number(c.stop_phi)});
  if (!pbsc) {
    c.available = true;
    return out;
  }
  const ThresholdDerivation& t = plan.thresholds();
  if (!t.available) {
    c.reason = "Theorem 3's thresholds are not available for this spec: " + t.reason;
    return out;
  }
  c.D = t.value.manifold_separation;
  c.delta_m = delta_m_fraction >= 0 ? delta_m_fraction * c.D : t.value.delta_m;
  c.separation = c.D - 2 * c.delta_m;
  c.basis_stretch = t.basis_stretch;
  c.hs_gain = t.hs_gain;
  c.bs_min = bs_scale * t.bs_min;
  // The generator's own formula at its own gains, as a guard that this restatement matches it.
  const double generated = 2 * t.bs_min * t.value.separation / (t.basis_stretch * t.hs_gain);
  if (!(std::abs(generated - t.value.eps_v_bound) <= 1e-9 * t.value.eps_v_bound)) {
    c.reason =
        fmt::format("εv* = {} of the generator is not 2σ(bs)(D − 2δm)/(c̄λ̄) = {}", t.value.eps_v_bound, generated);
    return out;
  }
  c.eps_v_bound = 2 * c.bs_min * c.separation / (c.basis_stretch * c.hs_gain);
  c.eps_v = plan.terms().pbsc_thresholds.has("eps_v") ? plan.terms().pbsc_thresholds.value.eps_v
                                                      : t.value.eps_v / t.value.eps_v_bound * c.eps_v_bound;
  if (!(c.separation > 0) || !(c.eps_v_bound > 0) || !std::isfinite(c.eps_v_bound)) {
    c.reason = fmt::format("D − 2δm = {:.4g} or εv* = {:.4g} is not positive", c.separation, c.eps_v_bound);
    return out;
  }
  out.arguments.insert(out.arguments.end(), {"--delta-m", argument_number(c.delta_m), "--eps-v",
                                             argument_number(c.eps_v), "--separation", argument_number(c.separation)});
  c.available = true;
  return out;
}

}  // namespace pcdgen
