// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// Traction of the ideal plant. The plant enforces the Pfaffian constraint exactly, so it can never
// slip; a real wheel transmits at most μN. At each control sample (not at every RK4 stage: the
// force changes little within a sample, and the cost stays one evaluation per sample) the
// generated Model::traction() gives, per contact of the spec's traction block, the squared force
// |F|² the constraint and the inputs need there and the normal force N; a sample where some
// contact needs |F| > μN is one the real robot would slip at, and is counted. The ratios are
// kept squared, (|F|/μN)², so a sample costs no square root per contact.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <cmath>
#include <limits>
#include <vector>

#include "pcdgen/dynamics.hpp"
#include "pcdgen/traction_limit.hpp"  // HasTraction, contact_count()

namespace pcdgen {

// Over the samples of one run: how often and how far the needed force exceeded μN.
struct TractionSummary {
  bool present = false;                // the model has a traction block
  long samples = 0;                    // samples checked
  long exceeded = 0;                   // samples where some contact needs |F| > μN
  double fraction = 0;                 // exceeded / samples
  double peak_ratio = 0;               // the largest |F|/(μN) (infinite where N ≤ 0)
  double peak_time = -1;               // the sample time of that peak
  int peak_contact = -1;               // its contact (Model::contact_names)
  std::vector<double> contact_peak;    // per contact: its largest |F|/(μN)
  std::vector<long> contact_exceeded;  // per contact: samples it exceeded μN at
};

// Over the updates of one run with the traction-limited command (ControlLoop::Config::
// traction_margin > 0): how often and how far the controller scaled its command.
struct TractionLimitSummary {
  double margin = 0;             // 0: the option was off (or the model has no traction block)
  long samples = 0;              // updates that judged their command
  long scaled = 0;               // of them, those whose command was scaled (c < 1)
  long infeasible = 0;           // of them, those where no c ∈ [0, 1] kept every contact within margin·μN
  double fraction = 0;           // scaled / samples
  double least_scale = 1;        // the smallest c
  double least_scale_time = -1;  // its sample time
  double mean_scale = 1;         // the mean c over the scaled samples
  double sum_scaled = 0;         // Σ c over the scaled samples

  void add(double c, bool beyond, double t) noexcept {
    ++samples;
    infeasible += beyond ? 1 : 0;
    if (c < 1) ++scaled, sum_scaled += c;
    if (c < least_scale) least_scale = c, least_scale_time = t;
  }
  void finish() noexcept {
    fraction = samples > 0 ? static_cast<double>(scaled) / static_cast<double>(samples) : 0;
    mean_scale = scaled > 0 ? sum_scaled / static_cast<double>(scaled) : 1;
  }
};

template <class Model>
struct TractionMonitor {
  static constexpr int nc = contact_count<Model>();
  Vec<nc> force2, normal, ratio2, peak2;
  Vec<nc> inverse_mu2;  // 1/μ² per contact
  Vec<Model::n> dq;
  Vec<Model::nv> dv;
  std::vector<long> exceeded_by_contact;

  TractionMonitor() {
    if constexpr (nc > 0)
      for (int k = 0; k < nc; ++k) inverse_mu2(k) = 1.0 / (Model::contact_mu[k] * Model::contact_mu[k]);
    peak2.setZero();
    exceeded_by_contact.assign(static_cast<std::size_t>(nc), 0);
  }

  // One sample at (q, v) with the accelerations dv the plant has under the applied inputs u.
  void sample(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
              const Vec<Model::nv>& dv, const Vec<Model::ni>& u, double t, TractionSummary& s) noexcept {
    if constexpr (nc > 0) {
      Model::traction(P, q, v, dv, u, force2, normal);
      // (|F|/μN)²; N ≤ 0 (a contact that lifts off) transmits nothing: any force exceeds it.
      constexpr double inf = std::numeric_limits<double>::infinity();
      ratio2.array() = (normal.array() > 0).select(force2.array() * inverse_mu2.array() / normal.array().square(), inf);
      ++s.samples;
      Eigen::Index worst = 0;
      const double largest = ratio2.maxCoeff(&worst);
      if (largest > 1) {
        ++s.exceeded;
        for (int k = 0; k < nc; ++k) exceeded_by_contact[k] += ratio2(k) > 1 ? 1 : 0;
      }
      if (largest > s.peak_ratio * s.peak_ratio || s.peak_contact < 0) {
        s.peak_ratio = std::sqrt(largest);
        s.peak_time = t;
        s.peak_contact = static_cast<int>(worst);
      }
      peak2 = peak2.cwiseMax(ratio2);
    } else {
      (void)P, (void)q, (void)v, (void)dv, (void)u, (void)t, (void)s;
    }
  }

  // What simulate() does at a sample: v̇ of the plant under the applied inputs u from its terms
  // at x, which w holds (the first RK4 stage's v̇, computed without calling the generated body),
  // then sample().
  void at_sample(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                 const Vec<Model::ni>& u, double t, Workspace<Model>& w, TractionSummary& s) noexcept {
    if constexpr (nc > 0) {
      reduced_dynamics_evaluated<Model>(P, v, u, dq, dv, w);
      sample(P, q, v, dv, u, t, s);
    } else {
      (void)P, (void)q, (void)v, (void)u, (void)t, (void)w, (void)s;
    }
  }

  void finish(TractionSummary& s) const {
    s.present = nc > 0;
    s.fraction = s.samples > 0 ? static_cast<double>(s.exceeded) / static_cast<double>(s.samples) : 0;
    s.contact_peak.clear();
    for (int k = 0; k < nc; ++k) s.contact_peak.push_back(std::sqrt(peak2(k)));
    s.contact_exceeded = exceeded_by_contact;
  }
};

}  // namespace pcdgen
