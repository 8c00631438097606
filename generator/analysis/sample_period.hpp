#pragma once
// Whether a control period T is short enough for the damping gains. Under a zero-order hold the
// damping of (19) and (24)/(25) acts for a whole sample: on one coordinate with inertia H it
// removes kd·T/H of the velocity per sample (Euler's step of H ė = −kd ė). Above 1 it reverses the
// velocity within a sample and the command chatters between signs; at 2 the sampled loop
// diverges. The diagonal ratios kd_i·T/Hr_ii and bs_j·T/Hs_jj are lower bounds of the coupled
// ratio T·λmax(H⁻¹K) (Rayleigh quotient at a unit vector), so a ratio above 1 here is one above 1
// in the loop; a coupling can make the loop's worse. Evaluated at sample points of the bounds: a
// warning for the user's rate, not a proof.
#include <string>
#include <vector>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "model/model.hpp"

namespace pcdgen {

struct SamplePeriodWarning {
  std::string gain;     // "kd" or "bs"
  std::string entry;    // "Hr[theta,theta]", "Hs[1,1]"
  double ratio = 0;     // gain·T/H at `at`, the largest over the sample points
  double rate_for_one;  // the control rate [Hz] at which that ratio is 1
  std::string at;       // the sample point, e.g. "theta = 0.81"
  std::string text() const;
};

// The ratios above 1 at 16 sample points of the shape bounds, largest first; `period` > 0 [s].
std::vector<SamplePeriodWarning> sample_period_warnings(const Model& model, const Decomposition& d,
                                                        const ControlTerms& terms, double period);

}  // namespace pcdgen
