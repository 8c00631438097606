// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// Monte Carlo studies of a closed loop (`simulate --monte-carlo N`): each run draws its initial
// configuration in a box around q0, and (with realism on) its plant parameters and noise from the
// run's seed. Success is judged in the quantities' own units: the stopping rule fired, AND s ended
// in the level set ϕs ≤ ε2 that rule certifies, AND every shape error (headings) is below an angle,
// AND (if one is given) the position error is below a distance. Metres and radians are never added.
// The level set, not a fixed distance, is the default because it is what the method promises: a
// fixed 2 cm rule failed every run of specs whose stopping levels are wider (docs/robustness.md).
// With obstacles (docs/obstacles.md) a run must also keep a positive clearance on every sample, and
// its start is drawn again (from the same seed's stream) until it is clear: a start inside an
// obstacle is not a state the controller can be asked to leave.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "pcdgen/clearance.hpp"
#include "pcdgen/simulation.hpp"

namespace pcdgen {

struct MonteCarloSettings {
  int runs = 0;
  double box_s = 0.1;                            // s(0) uniform in s0 ± box_s, per coordinate
  double box_r = 0.2;                            // r(0) uniform in r0 ± box_r, per coordinate
  double position_tolerance = unlimited;         // success: error_s_final ≤ this (units of s); none by default
  double heading_tolerance = 0.0873;             // and error_r_max ≤ this [rad] (5°)
  const ClearanceGeometry* obstacles = nullptr;  // the spec's obstacles (its simulator's main), or none
  int start_draws = 100;                         // draws of a clear start before the run is given up
};

struct MonteCarloRun {
  unsigned seed = 0;
  bool stopped = false, success = false;
  double t_stop = -1, error_s = 0, error_r = 0, phi_s = 0, stop_phi = 0, peak_u_cmd = 0, limited_fraction = 0;
  // The traction check (runtime/pcdgen/traction.hpp), where the model has a traction block: the
  // fraction of samples some contact needed more than μN, and the largest |F|/(μN).
  bool traction = false;
  double traction_fraction = 0, traction_peak_ratio = 0;
  // With obstacles: the least clearance over the run's samples [m] (NaN if a sample's was not
  // finite), and how many starts were drawn (1: the first was clear; 0: none of start_draws was,
  // and the run was not simulated).
  bool obstacles = false;
  double clearance_least = 0;
  int start_draws = 1;
  ContactApproach contact;  // the approach to the first contact, if the run touched
  // The PBSC's obstacle rule (supervisors.hpp): manifolds passed over, switches with none clear.
  long switch_refused_candidates = 0, switch_fallbacks = 0;
  std::vector<double> start;  // the drawn initial configuration q(0), so a run can be repeated alone
};

// Median, 90th percentile (nearest rank) and worst of a sample; all -1 for an empty one. Values
// that are not finite (a quantity the run could not establish, e.g. an error whose solve did not
// converge) are left out, and counted.
struct Distribution {
  double median = -1, p90 = -1, worst = -1;
  int not_finite = 0;
};

inline Distribution distribution(std::vector<double> v) {
  Distribution d;
  const auto finite_end = std::partition(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  d.not_finite = static_cast<int>(v.end() - finite_end);
  v.erase(finite_end, v.end());
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  d.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  d.p90 = v[static_cast<std::size_t>(std::ceil(0.9 * static_cast<double>(n))) - 1];
  d.worst = v.back();
  return d;
}

// The initial configuration of run `seed`: q0 plus a uniform draw in the box (velocities zero,
// which every constraint admits). With obstacles, the draws go on in the same stream until one is
// clear (at most mc.start_draws); `draws` is how many were made, 0 if none was clear.
template <class Model>
Vec<Model::n> draw_initial_configuration(const Vec<Model::n>& q0, const MonteCarloSettings& mc, unsigned seed,
                                         int* draws = nullptr) {
  std::mt19937 rng(seed * 2654435761u + 11u);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Vec<Model::n> q = q0;
  for (int k = 1; k <= std::max(1, mc.start_draws); ++k) {
    q = q0;
    for (int i = 0; i < Model::n; ++i) q(i) += (i < Model::ns ? mc.box_s : mc.box_r) * unit(rng);
    if (!mc.obstacles || least_clearance(*mc.obstacles, q.data()) > 0) {
      if (draws) *draws = k;
      return q;
    }
  }
  if (draws) *draws = 0;
  return q;
}

// A logger that keeps the least clearance over the run's rows and the approach to its first
// contact, and writes nothing.
class ClearanceWatch {
 public:
  explicit ClearanceWatch(const ClearanceGeometry& g) : g_(g) {}
  void header() const {}
  template <class Row>
  void row(const Row& r) const {
    const double c = least_clearance(g_, r.q.data());
    least_ = least_of(least_, c);
    bool clipped = false;
    for (int i = 0; i < r.u_cmd.size(); ++i) clipped = clipped || input_clipped(r.u_cmd(i), r.c.u(i));
    contact_.observe(r.t, c, clipped);
  }
  double least() const { return least_; }
  const ContactApproach& contact() const { return contact_; }

 private:
  const ClearanceGeometry& g_;
  mutable double least_ = std::numeric_limits<double>::infinity();  // row() is const, as simulate() asks
  mutable ContactApproach contact_;
};

template <class Model>
MonteCarloRun monte_carlo_run(const typename Model::Params& P, const typename Model::Gains& G, const Vec<Model::n>& q0,
                              SimulationSettings settings, const MonteCarloSettings& mc, unsigned seed) {
  settings.realism.seed = seed;
  settings.progress = false;
  MonteCarloRun r;
  r.seed = seed;
  r.obstacles = mc.obstacles != nullptr;
  State<Model> x;
  x.q = draw_initial_configuration<Model>(q0, mc, seed, &r.start_draws);
  x.v.setZero();
  r.start.assign(x.q.data(), x.q.data() + Model::n);
  if (r.start_draws == 0) {  // no clear start in the box: nothing to simulate, and not a success
    r.clearance_least = least_clearance(*mc.obstacles, x.q.data());
    return r;
  }
  SimulationSummary s;
  if (mc.obstacles) {
    const ClearanceWatch watch(*mc.obstacles);
    s = simulate<Model>(P, G, x, settings, watch);
    r.clearance_least = watch.least();
    r.contact = watch.contact();
  } else {
    const CsvLogger<Model> no_log(nullptr);
    s = simulate<Model>(P, G, x, settings, no_log);
  }
  r.stopped = s.converged;
  r.t_stop = s.t_stop;
  r.switch_refused_candidates = s.switch_refused_candidates;
  r.switch_fallbacks = s.switch_fallbacks;
  r.error_s = s.error_s_final;
  r.error_r = s.error_r_max;
  r.phi_s = s.phi_s_final;
  r.stop_phi = s.stop_phi;
  for (const auto& in : s.inputs)
    r.peak_u_cmd = std::max(r.peak_u_cmd, in.peak_u_cmd),
    r.limited_fraction = std::max(r.limited_fraction, in.limited_fraction);
  r.traction = s.traction.present;
  r.traction_fraction = s.traction.fraction;
  r.traction_peak_ratio = s.traction.peak_ratio;
  r.success = r.stopped && r.phi_s <= r.stop_phi && r.error_r <= mc.heading_tolerance &&
              (std::isinf(mc.position_tolerance) || r.error_s <= mc.position_tolerance) &&
              (!r.obstacles || r.clearance_least > 0);
  return r;
}

}  // namespace pcdgen
