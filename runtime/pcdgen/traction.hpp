// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// Traction of the ideal plant. The plant enforces the Pfaffian constraint exactly, so it can never
// slip; a real wheel transmits at most μN. At each control sample (not at every RK4 stage: the
// force changes little within a sample, and the cost stays one evaluation per sample) the
// generated Model::traction() gives, per contact of the spec's traction block, the squared force
// |F|² the constraint and the inputs need there and the normal force N; a sample where some
// contact needs |F| > μN is one the real robot would slip at, and is counted. The ratios are
// kept squared, (|F|/μN)², so a sample costs no square root per contact; where every N depends on
// the parameters alone (Model::traction_normal_fixed, the static loads of the systems here),
// prepare() keeps 1/(μN)² per contact for the run's parameters, and a sample costs no division.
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
  using Params = typename Model::Params;
  Vec<nc> force2, normal, ratio2, peak2;
  Vec<nc> inverse_mu2;          // 1/μ² per contact
  Vec<nc> inverse_limit2;       // 1/(μN)² per contact for the prepared parameters
  Vec<nc> exceeded_by_contact;  // per contact, the samples beyond μN (whole numbers: the count vectorises)
  Vec<Model::n> dq;
  Vec<Model::nv> dv;

  TractionMonitor() {
    if constexpr (nc > 0)
      for (int k = 0; k < nc; ++k) inverse_mu2(k) = 1.0 / (Model::contact_mu[k] * Model::contact_mu[k]);
    peak2.setZero();
    exceeded_by_contact.setZero();
  }

  // For a model whose normal forces depend on the parameters alone: their limits for P, once. The
  // samples that pass this same P (the same object, unchanged since) use them; any other P, or a
  // normal force ≤ 0 here, takes the general path, which evaluates N at every sample.
  void prepare(const Params& P) noexcept {
    fixed_for_ = nullptr;
    if constexpr (nc > 0) {
      if constexpr (Model::traction_normal_fixed) {
        Model::traction_normal(P, Vec<Model::n>::Zero().eval(), Vec<Model::nv>::Zero().eval(), normal);
        if ((normal.array() > 0).all()) {
          inverse_limit2.array() = inverse_mu2.array() / normal.array().square();
          fixed_for_ = &P;
        }
      }
    }
    (void)P;
  }

  // One sample at (q, v) with the accelerations dv the plant has under the applied inputs u.
  void sample(const Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v, const Vec<Model::nv>& dv,
              const Vec<Model::ni>& u, double t, TractionSummary& s) noexcept {
    if constexpr (nc > 0) {
      if (&P == fixed_for_) {
        Model::traction_force2(P, q, v, dv, u, force2);
        ratio2 = force2.cwiseProduct(inverse_limit2);
      } else {
        Model::traction(P, q, v, dv, u, force2, normal);
        // (|F|/μN)²; N ≤ 0 (a contact that lifts off) transmits nothing: any force exceeds it.
        constexpr double inf = std::numeric_limits<double>::infinity();
        ratio2.array() =
            (normal.array() > 0).select(force2.array() * inverse_mu2.array() / normal.array().square(), inf);
      }
      tally(t, s);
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
    s.contact_exceeded.clear();
    for (int k = 0; k < nc; ++k) s.contact_exceeded.push_back(std::lround(exceeded_by_contact(k)));
  }

 private:
  const Params* fixed_for_ = nullptr;  // the parameters inverse_limit2 is for, or none
  double peak_largest2_ = 0;           // the run's peak ratio, squared

  // The sample's ratios into the run's counts and peaks; the contact of a peak is looked for only
  // when the sample sets one.
  void tally(double t, TractionSummary& s) noexcept {
    ++s.samples;
    const double largest = ratio2.maxCoeff();
    if (largest > 1) {
      ++s.exceeded;
      exceeded_by_contact.array() += (ratio2.array() > 1).select(Vec<nc>::Ones().array(), 0.0);
    }
    if (largest > peak_largest2_ || s.peak_contact < 0) {
      Eigen::Index worst = 0;
      ratio2.maxCoeff(&worst);
      peak_largest2_ = largest;  // kept squared: sqrt(x)² need not be x, and would find a new peak every time
      s.peak_ratio = std::sqrt(largest);
      s.peak_time = t;
      s.peak_contact = static_cast<int>(worst);
    }
    peak2 = peak2.cwiseMax(ratio2);
  }
};

}  // namespace pcdgen
