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
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pcdgen/simulation.hpp"

namespace pcdgen {

struct MonteCarloSettings {
  int runs = 0;
  double box_s = 0.1;                     // s(0) uniform in s0 ± box_s, per coordinate
  double box_r = 0.2;                     // r(0) uniform in r0 ± box_r, per coordinate
  double position_tolerance = unlimited;  // success: error_s_final ≤ this (units of s); none by default
  double heading_tolerance = 0.0873;      // and error_r_max ≤ this [rad] (5°)
};

struct MonteCarloRun {
  unsigned seed = 0;
  bool stopped = false, success = false;
  double t_stop = -1, error_s = 0, error_r = 0, phi_s = 0, stop_phi = 0, peak_u_cmd = 0, limited_fraction = 0;
  // The traction check (runtime/pcdgen/traction.hpp), where the model has a traction block: the
  // fraction of samples some contact needed more than μN, and the largest |F|/(μN).
  bool traction = false;
  double traction_fraction = 0, traction_peak_ratio = 0;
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
// which every constraint admits).
template <class Model>
Vec<Model::n> draw_initial_configuration(const Vec<Model::n>& q0, const MonteCarloSettings& mc, unsigned seed) {
  std::mt19937 rng(seed * 2654435761u + 11u);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Vec<Model::n> q = q0;
  for (int i = 0; i < Model::n; ++i) q(i) += (i < Model::ns ? mc.box_s : mc.box_r) * unit(rng);
  return q;
}

template <class Model>
MonteCarloRun monte_carlo_run(const typename Model::Params& P, const typename Model::Gains& G, const Vec<Model::n>& q0,
                              SimulationSettings settings, const MonteCarloSettings& mc, unsigned seed) {
  settings.realism.seed = seed;
  settings.progress = false;
  State<Model> x;
  x.q = draw_initial_configuration<Model>(q0, mc, seed);
  x.v.setZero();
  const CsvLogger<Model> no_log(nullptr);
  const SimulationSummary s = simulate<Model>(P, G, x, settings, no_log);
  MonteCarloRun r;
  r.seed = seed;
  r.stopped = s.converged;
  r.t_stop = s.t_stop;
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
              (std::isinf(mc.position_tolerance) || r.error_s <= mc.position_tolerance);
  return r;
}

}  // namespace pcdgen
