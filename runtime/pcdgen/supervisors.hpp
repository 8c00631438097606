// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// Supervisors that choose the shape reference: PBVC (Sec. IV-A: the excitation profile r_o(t)
// until the stopping criterion κs ≤ ε1, ϕs ≤ ε2, then r_d) and PBSC (Th. 3: switch between
// configurations r_σ when s is near the current switching manifold G_σ with small νs, then a last
// switch to r_d once ϕs ≤ δo and κs ≤ ε1). Fixed capacity, allocation-free.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <algorithm>
#include <cmath>
#include <limits>

#include "pcdgen/clearance.hpp"
#include "pcdgen/dynamics.hpp"
#include "pcdgen/least_squares.hpp"
#include "pcdgen/settings.hpp"

namespace pcdgen {

// Whether shape coordinate i is part of the goal: not left free by the spec's control.free (a
// header generated before that key has none free).
template <class Model>
constexpr bool shape_regulated(int i) noexcept {
  if constexpr (requires { Model::r_free; })
    return !Model::r_free[i];
  else
    return true;
}

// max_i |x_i| over the regulated shape coordinates (0 when none is).
template <class Model>
double regulated_max_abs(const Vec<Model::nr>& x) noexcept {
  double largest = 0;
  for (int i = 0; i < Model::nr; ++i)
    if (shape_regulated<Model>(i)) largest = std::max(largest, std::abs(x(i)));
  return largest;
}

struct Measures {
  double phi_s = 0, kappa_s = 0, V_s = 0, nu_norm = 0;
  double s_speed = 0;  // ‖ṡ‖ = ‖Ds νs‖: Lemma 2's speed, whatever the basis
};

template <class Model>
Measures measure(const typename Model::Params& P, const typename Model::Gains& G, const Vec<Model::n>& q,
                 const Vec<Model::nv>& v, const Workspace<Model>& w) noexcept {
  Measures m;
  const auto nus = v.template head<Model::nu>();
  Vec<Model::nu> Hs_nus;
  pattern_times(w.terms.Hs, nus, Hs_nus);
  m.phi_s = Model::phi_s(P, G, q);
  m.kappa_s = 0.5 * nus.dot(Hs_nus);
  m.V_s = m.kappa_s + m.phi_s;
  m.nu_norm = nus.norm();
  m.s_speed = w.dq.template head<Model::ns>().norm();
  return m;
}

// What the distances below evaluate into.
template <class Model>
struct DistanceScratch {
  typename Model::Kinematics k;
  Vec<Model::ns> grad = Vec<Model::ns>::Zero();
  typename Model::PotentialHessian hess;
};

// The correction toward G_σ = {s : Ds(r_σ)ᵀ ∇ϕs(s) = 0} (eq. 26): the minimum-norm x = J⁺g,
// g = Ds(r_σ)ᵀ∇ϕs(s), J = Ds(r_σ)ᵀ∇²ϕs(s), so that s − x is the nearest point of
// {y : g + J(y − s) = 0} (exact for a quadratic ϕs, a first-order estimate otherwise). J is
// applied through the patterns of Ds and ∇²ϕs, never formed (least_squares.hpp). False when the
// solve did not converge.
template <class Model>
bool manifold_correction(const typename Model::Params& P, const typename Model::Gains& G, const Vec<Model::n>& q,
                         const Vec<Model::nr>& r_sigma, DistanceScratch<Model>& z, Vec<Model::ns>& x) noexcept {
  constexpr int ns = Model::ns, nu = Model::nu;
  Vec<Model::n> q_sigma = q;
  q_sigma.template tail<Model::nr>() = r_sigma;
  Model::kinematics(P, q_sigma, z.k);
  Model::phi_s_derivatives(P, G, q, z.grad, z.hess);
  Vec<nu> g;
  pattern_transpose_times(z.k.Ds, z.grad, g);
  const auto J = [&](const Vec<ns>& x, Vec<nu>& y) {
    Vec<ns> Hx;
    pattern_times(z.hess, x, Hx);
    pattern_transpose_times(z.k.Ds, Hx, y);
  };
  const auto J_transpose = [&](const Vec<nu>& y, Vec<ns>& x) {
    Vec<ns> Dy;
    pattern_times(z.k.Ds, y, Dy);
    pattern_transpose_times(z.hess, Dy, x);
  };
  return min_norm_least_squares<nu, ns>(J, J_transpose, g, x).converged;
}

// dist(s, G_σ) = ‖x‖ of that correction. NaN when the solve did not converge: a distance that was
// not established cannot justify a switch (Theorem 3's conditions 2 and (28)).
template <class Model>
double manifold_distance(const typename Model::Params& P, const typename Model::Gains& G, const Vec<Model::n>& q,
                         const Vec<Model::nr>& r_sigma, DistanceScratch<Model>& z) noexcept {
  Vec<Model::ns> x;
  return manifold_correction<Model>(P, G, q, r_sigma, z, x) ? x.norm() : std::numeric_limits<double>::quiet_NaN();
}

// The Newton step of ϕs on the slice s + range(Ds(r_σ)), with Ds, ∇ϕs and ∇²ϕs as the last
// manifold_correction left them in z: a = (DsᵀHDs)⁺Dsᵀ∇ϕs and step = Ds a, so that s − step
// estimates where the locked shape r_σ takes s (it can only move along Ds(r_σ)νs, and
// Dsᵀ∇ϕs = 0 at the minimiser of ϕs on that slice, a point of G_σ). False if the solve did not
// converge.
template <class Model>
bool slice_step(const DistanceScratch<Model>& z, Vec<Model::ns>& step) noexcept {
  constexpr int ns = Model::ns, nu = Model::nu;
  Vec<nu> g;
  pattern_transpose_times(z.k.Ds, z.grad, g);
  const auto A = [&](const Vec<nu>& y, Vec<nu>& out) {  // DsᵀHDs, symmetric
    Vec<ns> Dy, HDy;
    pattern_times(z.k.Ds, y, Dy);
    pattern_times(z.hess, Dy, HDy);
    pattern_transpose_times(z.k.Ds, HDy, out);
  };
  Vec<nu> a;
  if (!min_norm_least_squares<nu, nu>(A, A, g, a).converged) return false;
  pattern_times(z.k.Ds, a, step);
  return true;
}

// Whether the generated Model carries the spec's obstacles (control.obstacles).
template <class Model>
constexpr bool has_obstacles() noexcept {
  return requires { Model::obstacles; };
}

// The obstacle rule of the PBSC (docs/obstacles.md): the least clearance along the straight path
// from s to s − x (x from slice_step), each robot's position moving along a segment; every disc and polygon inflated by
// the robot radius, and the robots' separation (pcdgen/clearance.hpp, exact). +∞ for a Model without obstacles; NaN
// never clear.
template <class Model>
double switch_path_clearance(const Vec<Model::n>& q, const Vec<Model::ns>& x) noexcept {
  if constexpr (has_obstacles<Model>()) {
    const Vec<Model::ns> s0 = q.template head<Model::ns>();
    const Vec<Model::ns> s1 = s0 - x;
    return segment_clearance(Model::obstacles, s0.data(), s1.data());
  } else {
    return std::numeric_limits<double>::infinity();
  }
}

template <class Model>
Vec<Model::nr> nearest_shape(const Vec<Model::nr>& target, const Vec<Model::n>& q) noexcept {
  Vec<Model::nr> r = target;
  for (int i = 0; i < Model::nr; ++i)
    if (Model::r_is_angle[i]) r(i) = nearest_equivalent(target(i), q(Model::ns + i));
  return r;
}

// The manifold a switch from σ takes at q: among W(s, σ) (the σ' ≠ σ whose strips are at least
// D − 2δm away, eq. 28) the ones whose path is clear (switch_path_clearance > 0), the farthest;
// when every member of W is refused, the farthest of W all the same (clear = false: the barrier
// fallback, docs/obstacles.md). sigma = −1 only when W is empty; `in_w` counts W, `refused` the
// members of W whose path is not clear.
struct ManifoldChoice {
  int sigma = -1;
  double strip = -1;  // dist(s, Ḡσ') of the one taken
  double path_clearance = std::numeric_limits<double>::infinity();
  int in_w = 0, refused = 0;
  bool clear = true;
};

template <class Model>
ManifoldChoice choose_manifold(const typename Model::Params& P, const typename Model::Gains& G, const Vec<Model::n>& q,
                               int sigma, const SwitchingThresholds& b, DistanceScratch<Model>& z) noexcept {
  ManifoldChoice c, farthest;
  for (int k = 0; k < Model::switching_count; ++k) {
    if (k == sigma) continue;
    Vec<Model::nr> r;
    Model::switching_configuration(P, G, k, r);
    Vec<Model::ns> x;
    if (!manifold_correction<Model>(P, G, q, nearest_shape<Model>(r, q), z, x)) continue;  // (28) not established
    const double strip = std::max(0.0, x.norm() - b.delta_m);
    if (!(strip >= b.separation)) continue;
    ++c.in_w;
    Vec<Model::ns> step;
    const double clearance =
        slice_step<Model>(z, step) ? switch_path_clearance<Model>(q, step) : std::numeric_limits<double>::quiet_NaN();
    if (strip > farthest.strip) farthest.sigma = k, farthest.strip = strip, farthest.path_clearance = clearance;
    if (!(clearance > 0)) {
      ++c.refused;
      continue;
    }
    if (strip > c.strip) c.sigma = k, c.strip = strip, c.path_clearance = clearance;
  }
  if (c.sigma < 0 && c.in_w > 0)
    c.sigma = farthest.sigma, c.strip = farthest.strip, c.path_clearance = farthest.path_clearance, c.clear = false;
  return c;
}

// Distance of s from the minimisers of ϕs, ‖(∇²ϕs)⁺ ∇ϕs‖: for a quadratic ϕs this is exactly
// ‖s − s_d‖, and for the formation potential (36) the formation error. NaN when the solve did not
// converge (the run summary then reports it as null, and no Monte Carlo run counts as a success).
template <class Model>
double potential_error(const typename Model::Params& P, const typename Model::Gains& G, const Vec<Model::n>& q,
                       DistanceScratch<Model>& z) noexcept {
  constexpr int ns = Model::ns;
  Model::phi_s_derivatives(P, G, q, z.grad, z.hess);
  const auto H = [&](const Vec<ns>& x, Vec<ns>& y) { pattern_times(z.hess, x, y); };
  const auto H_transpose = [&](const Vec<ns>& y, Vec<ns>& x) { pattern_transpose_times(z.hess, y, x); };
  Vec<ns> x;
  const LeastSquaresResult solve = min_norm_least_squares<ns, ns>(H, H_transpose, z.grad, x);
  return solve.converged ? x.norm() : std::numeric_limits<double>::quiet_NaN();
}

inline constexpr int max_events = 512;

// One switch of the PBSC, with what Theorem 3 asks checked at that instant: the values of ϕs
// (condition 1: above δo), dist(s, G_σ(i)) (2: within δm), ‖ṡ‖ (3: within εv), the distance of the
// chosen manifold's strip (28), and the practice additions (r settled). sigma = -1: final switch.
struct SwitchEvent {
  double t = 0, phi_s = 0, kappa_s = 0;
  double distance = 0;         // dist(s, G_σ(i)) before the switch
  double speed = 0;            // ‖ṡ‖
  double target_distance = 0;  // dist(s, Ḡσ(i+1)): at least D − 2δm for a Theorem 3 switch
  double r_error = 0, r_rate = 0;
  // The obstacle rule: the clearance of the taken manifold's path (+∞ without obstacles) and how
  // many members of W(s, σ) it refused at this instant.
  double path_clearance = std::numeric_limits<double>::infinity();
  int refused = 0;
  int from = 0, sigma = 0;
  bool outside_level_set = false, in_strip = false, slow = false, separated = false, settled = false;
  bool clear = true;  // false: the obstacle rule refused every member of W(s, σ) (the fallback switch)
};

struct EventLog {
  int count = 0;
  std::array<double, max_events> time{}, phi_s{};
  std::array<int, max_events> sigma{};
  std::array<SwitchEvent, max_events> events{};
  void record(const SwitchEvent& e) noexcept {
    if (count < max_events)
      time[count] = e.t, phi_s[count] = e.phi_s, sigma[count] = e.sigma, events[count] = e, ++count;
  }
  void record(double t, double phi, int s) noexcept {
    SwitchEvent e;
    e.t = t, e.phi_s = phi, e.sigma = s;
    record(e);
  }
};

template <class Model>
struct PbvcSupervisor {
  bool stopped = false;
  double t_stop = -1;
  Vec<Model::nr> r_final;

  // Reference (ro, ṙo, r̈o) at time t; fires the stopping criterion of Sec. IV-A.
  void reference(const typename Model::Params& P, const typename Model::Gains& G, double t, const Vec<Model::n>& q,
                 const Measures& m, const Vec<Model::nr>& r_target, Vec<Model::nr>& ro, Vec<Model::nr>& dro,
                 Vec<Model::nr>& ddro) noexcept {
    if (!stopped && m.kappa_s <= G.pbvc_stop.kappa && m.phi_s <= G.pbvc_stop.phi) {
      stopped = true;
      t_stop = t;
      r_final = nearest_shape<Model>(r_target, q);
    }
    if (stopped) {
      ro = r_final;
      dro.setZero();
      ddro.setZero();
    } else {
      Model::profile(P, G, t, ro, dro, ddro);
    }
  }
  int sigma() const noexcept { return stopped ? 0 : 1; }
};

template <class Model>
struct PbscSupervisor {
  SwitchingThresholds settings;  // the generated Gains::pbsc_thresholds unless a caller overrides them
  int sigma = 0;                 // index into the switching set; -1 once the final switch to r_d has fired
  bool stopped = false;
  double t_stop = -1;
  Vec<Model::nr> r_ref;
  EventLog switches;
  long blocked = 0;    // samples where 1)-3) held but W(s, σ) was empty
  long fallbacks = 0;  // switches taken with every path in W(s, σ) not clear: the farthest, as without the rule
  long refused_candidates = 0;  // members of W(s, σ) passed over by the obstacle rule, over the switches
  DistanceScratch<Model> scratch;

  void start(const typename Model::Params& P, const typename Model::Gains& G, const Vec<Model::n>& q) noexcept {
    sigma = 0;
    Vec<Model::nr> r;
    Model::switching_configuration(P, G, 0, r);
    r_ref = nearest_shape<Model>(r, q);
  }

  void update(const typename Model::Params& P, const typename Model::Gains& G, double t, const Vec<Model::n>& q,
              const Vec<Model::nv>& v, const Measures& m, const Vec<Model::nr>& r_target) noexcept {
    if (stopped) return;
    SwitchEvent e;
    e.t = t, e.phi_s = m.phi_s, e.kappa_s = m.kappa_s, e.speed = m.s_speed, e.from = sigma;
    e.r_error = regulated_max_abs<Model>(q.template tail<Model::nr>() - r_ref);
    e.r_rate = regulated_max_abs<Model>(v.template tail<Model::nr>());
    e.settled = e.r_error <= settings.eps_r && e.r_rate <= settings.eps_dr;
    e.outside_level_set = m.phi_s > G.pbsc_stop.phi;
    if (!e.outside_level_set) {
      // s ∈ L_δo: no more switching among the σ; the final switch to r_d once κs ≤ ε1.
      if (m.kappa_s > G.pbsc_stop.kappa) return;
      stopped = true;
      t_stop = t;
      sigma = -1;
      r_ref = nearest_shape<Model>(r_target, q);
      e.sigma = -1;
      switches.record(e);
      return;
    }
    if (Model::switching_count < 2) return;
    e.slow = m.s_speed <= settings.eps_v;
    if (!e.slow || (settings.settle && !e.settled)) return;
    e.distance = manifold_distance<Model>(P, G, q, r_ref, scratch);
    e.in_strip = e.distance <= settings.delta_m;  // false for NaN: not established
    if (!e.in_strip) return;
    // W(s, σ): the manifolds whose strips are at least D − 2δm away; of those whose path is clear
    // of the obstacles, the farthest is taken; with none clear, the farthest of W (counted).
    const ManifoldChoice choice = choose_manifold<Model>(P, G, q, sigma, settings, scratch);
    if (choice.sigma < 0) {
      ++blocked;
      return;
    }
    refused_candidates += choice.refused;
    fallbacks += choice.clear ? 0 : 1;
    e.clear = choice.clear;
    const int best = choice.sigma;
    e.separated = true;
    e.target_distance = choice.strip;
    e.path_clearance = choice.path_clearance;
    e.refused = choice.refused;
    e.sigma = best;
    sigma = best;
    Vec<Model::nr> r;
    Model::switching_configuration(P, G, best, r);
    r_ref = nearest_shape<Model>(r, q);
    switches.record(e);
  }
};

// Theorem 3's conditions at a state as PbscSupervisor::update() judges them, every one evaluated
// and nothing switched: why a run that ended without stopping had not switched on (the
// summary's `pbsc_final`). `sigma` is the manifold a switch would take (−1 with none).
template <class Model>
SwitchEvent pbsc_conditions(const PbscSupervisor<Model>& s, const typename Model::Params& P,
                            const typename Model::Gains& G, double t, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                            const Measures& m, DistanceScratch<Model>& scratch) noexcept {
  const SwitchingThresholds& b = s.settings;
  SwitchEvent e;
  e.t = t, e.phi_s = m.phi_s, e.kappa_s = m.kappa_s, e.speed = m.s_speed, e.from = s.sigma, e.sigma = -1;
  e.r_error = regulated_max_abs<Model>(q.template tail<Model::nr>() - s.r_ref);
  e.r_rate = regulated_max_abs<Model>(v.template tail<Model::nr>());
  e.settled = e.r_error <= b.eps_r && e.r_rate <= b.eps_dr;
  e.outside_level_set = m.phi_s > G.pbsc_stop.phi;
  e.slow = m.s_speed <= b.eps_v;
  e.distance = manifold_distance<Model>(P, G, q, s.r_ref, scratch);
  e.in_strip = e.distance <= b.delta_m;
  const ManifoldChoice choice = choose_manifold<Model>(P, G, q, s.sigma, b, scratch);
  e.refused = choice.refused;
  e.clear = choice.clear;
  if (choice.sigma >= 0) {
    e.sigma = choice.sigma, e.target_distance = choice.strip, e.path_clearance = choice.path_clearance;
    e.separated = true;
    return e;
  }
  // W empty: the farthest manifold of all, so the summary says how far (28) is from holding.
  e.target_distance = -1;
  for (int k = 0; k < Model::switching_count; ++k) {
    if (k == s.sigma) continue;
    Vec<Model::nr> r;
    Model::switching_configuration(P, G, k, r);
    const double distance = manifold_distance<Model>(P, G, q, nearest_shape<Model>(r, q), scratch);
    if (!std::isfinite(distance)) continue;
    const double strip = std::max(0.0, distance - b.delta_m);
    if (strip > e.target_distance) e.target_distance = strip, e.sigma = k;
  }
  e.separated = e.sigma >= 0 && e.target_distance >= b.separation;
  return e;
}

}  // namespace pcdgen
