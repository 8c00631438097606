// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// A traction-limited command (docs/deploy.md): a command u0 + c·u with the largest c ∈ [0, 1]
// such that every contact of the spec's traction block needs |F| ≤ margin·μN at the measured
// state. ControlLoop passes the s-loop's command as u0 and the r-loop's share as u (the s-dynamics'
// passivity, eq. 21, needs us whole), or u0 = 0 and the whole command; the laws' torques are what
// they are, only the scaled part shrinks to what friction can transmit.
//
// At a state (q, v) the accelerations v̇ are affine in u (the reduced dynamics are linear in the
// inputs) and so is the constraint force F = λ(v̇, u) that Model::traction() squares: |F(c u)|² is
// a quadratic A + B c + D c² in c with D ≥ 0 (a squared norm of an affine map), recovered exactly
// from three evaluations at c = 0, 1, −1. Per contact the c it allows form one interval (the
// sublevel set of a convex quadratic); their intersection's upper end is the scale.
//
// Where no c ∈ [0, 1] satisfies every contact (most often c = 0 already exceeds: the state's own
// need for force, e.g. the centripetal m ν ω of a turning wheel pair, which no input removes at
// this instant) the command is scaled by the c that minimises the largest |F|/(margin μN) instead
// and the result says infeasible. A contact with N ≤ 0 (lifted off) transmits nothing: it makes the
// state infeasible and is left out of the scale.
//
// noexcept, allocation-free, no I/O: it runs inside ControlLoop::update().
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <algorithm>
#include <cmath>
#include <limits>

#include "pcdgen/dynamics.hpp"

namespace pcdgen {

// A generated Model with a traction block (the spec's `traction`).
template <class Model>
concept HasTraction = requires {
  Model::contact_count;
};

template <class Model>
constexpr int contact_count() {
  if constexpr (HasTraction<Model>)
    return Model::contact_count;
  else
    return 0;
}

// The spec's traction.command_margin (0 without it, or without a traction block): the default of
// ControlLoop::Config::traction_margin and of the simulator's --traction-limit.
template <class Model>
constexpr double model_traction_margin() {
  if constexpr (HasTraction<Model>)
    return Model::traction_command_margin;
  else
    return 0;
}

// What one scaling did.
struct TractionScale {
  double scale = 1;         // c: the command applied is u0 + c·u
  double ratio = 0;         // the largest |F(c u)| / (μN) over the contacts (infinite at N ≤ 0)
  bool infeasible = false;  // no c ∈ [0, 1] keeps every contact within margin·μN
  // ControlLoop: c scaled only the r-loop's share of the command, the s-loop's kept whole
  // (ControlLoop::scale_r_loop_first); false: c scaled the whole command.
  bool r_loop_only = false;
};

namespace traction_detail {

// The c ∈ [0, 1] with D c² + B c + E ≤ 0, as [lo, hi]; lo > hi when none.
inline void allowed_interval(double D, double B, double E, double& lo, double& hi) noexcept {
  lo = 0, hi = 1;
  // D ≥ 0 up to round-off; a D within round-off of 0 is a line.
  if (D > 1e-14 * (std::abs(B) + std::abs(E))) {
    const double disc = B * B - 4 * D * E;
    if (!(disc >= 0)) {
      lo = 1, hi = 0;
      return;
    }
    // The roots without cancellation: q = −(B + sign(B)√disc)/2, roots q/D and E/q.
    const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
    double r1 = q / D, r2 = q != 0 ? E / q : r1;
    if (r1 > r2) std::swap(r1, r2);
    lo = std::max(lo, r1), hi = std::min(hi, r2);
  } else if (B > 0) {
    hi = std::min(hi, -E / B);
  } else if (B < 0) {
    lo = std::max(lo, -E / B);
  } else if (E > 0) {
    lo = 1, hi = 0;
  }
}

}  // namespace traction_detail

// The scale c for the command u0 + c·u at (q, v), with w holding the terms at (q, v)
// (evaluate_terms(), as control_step() leaves them). margin > 0. For a model without a traction
// block: scale 1. |F|² stays a quadratic in c with the offset u0 (F is affine in the input); c = 0
// is u0 alone, so with u0 = 0 this is the scale of the whole command.
template <class Model>
TractionScale traction_scale(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                             const Vec<Model::ni>& u0, const Vec<Model::ni>& u, double margin,
                             Workspace<Model>& w) noexcept {
  TractionScale out;
  if constexpr (HasTraction<Model>) {
    constexpr int nc = Model::contact_count;
    Vec<nc> f0, fp, fm, normal;
    Vec<Model::n> dq;
    Vec<Model::nv> dv;
    Vec<Model::ni> uc;
    w.constants.at(P);                        // reduced_dynamics_evaluated() reads the parameter terms at P
    Model::traction_normal(P, q, v, normal);  // N depends on (q, v), not on the input: once per call
    const auto force2 = [&](double c, Vec<nc>& f2) {
      uc = u0 + c * u;
      reduced_dynamics_evaluated<Model>(P, v, uc, dq, dv, w);
      Model::traction_force2(P, q, v, dv, uc, f2);
    };
    force2(1, fp);
    Vec<nc> bound;  // (margin μ N)²
    bool within = true;
    for (int k = 0; k < nc; ++k) {
      const double limit = margin * Model::contact_mu[k] * normal(k);
      bound(k) = normal(k) > 0 ? limit * limit : 0;
      within = within && normal(k) > 0 && fp(k) <= bound(k);
    }
    const auto ratio_at = [&](double c, const Vec<nc>& A, const Vec<nc>& B, const Vec<nc>& D) {
      double worst = 0;
      for (int k = 0; k < nc; ++k) {
        const double mu_n = Model::contact_mu[k] * normal(k);
        const double f2 = std::max(0.0, A(k) + c * (B(k) + c * D(k)));
        worst = std::max(worst, mu_n > 0 ? std::sqrt(f2) / mu_n : std::numeric_limits<double>::infinity());
      }
      return worst;
    };
    if (within) {  // the command as computed, bit for bit
      for (int k = 0; k < nc; ++k)
        out.ratio = std::max(out.ratio, std::sqrt(fp(k)) / (Model::contact_mu[k] * normal(k)));
      return out;
    }
    force2(0, f0);
    force2(-1, fm);
    const Vec<nc> A = f0, B = 0.5 * (fp - fm), D = 0.5 * (fp + fm) - f0;
    double lo = 0, hi = 1;
    for (int k = 0; k < nc; ++k) {
      if (!(normal(k) > 0)) {
        out.infeasible = true;  // lifted off: no c helps, and it does not constrain the others
        continue;
      }
      double lo_k = 0, hi_k = 1;
      traction_detail::allowed_interval(D(k), B(k), A(k) - bound(k), lo_k, hi_k);
      lo = std::max(lo, lo_k), hi = std::min(hi, hi_k);
    }
    if (lo <= hi) {
      out.scale = std::clamp(hi, 0.0, 1.0);
    } else {
      // The c with the least worst ratio over the contacts with N > 0: a maximum of convex
      // quadratics is convex, so a golden-section search finds it (to ~1e-12 in 60 steps).
      out.infeasible = true;
      const auto worst_scaled = [&](double c) {
        double worst = 0;
        for (int k = 0; k < nc; ++k)
          if (normal(k) > 0) worst = std::max(worst, (A(k) + c * (B(k) + c * D(k))) / bound(k));
        return worst;
      };
      constexpr double golden = 0.6180339887498949;
      double a = 0, b = 1, c1 = b - golden * (b - a), c2 = a + golden * (b - a);
      double h1 = worst_scaled(c1), h2 = worst_scaled(c2);
      for (int i = 0; i < 60; ++i) {
        if (h1 <= h2) {
          b = c2, c2 = c1, h2 = h1;
          c1 = b - golden * (b - a), h1 = worst_scaled(c1);
        } else {
          a = c1, c1 = c2, h1 = h2;
          c2 = a + golden * (b - a), h2 = worst_scaled(c2);
        }
      }
      out.scale = std::clamp(0.5 * (a + b), 0.0, 1.0);
    }
    out.ratio = ratio_at(out.scale, A, B, D);
  } else {
    (void)P, (void)q, (void)v, (void)u0, (void)u, (void)margin, (void)w;
  }
  return out;
}

// The scale c of the whole command c·u.
template <class Model>
TractionScale traction_scale(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                             const Vec<Model::ni>& u, double margin, Workspace<Model>& w) noexcept {
  return traction_scale<Model>(P, q, v, Vec<Model::ni>::Zero().eval(), u, margin, w);
}

}  // namespace pcdgen
