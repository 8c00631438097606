// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// Fixed-step classical Runge-Kutta (RK4) for the decomposed dynamics, inputs held constant
// over the step (zero-order hold when the control is sampled).
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include "pcdgen/dynamics.hpp"

namespace pcdgen {

template <class Model>
struct State {
  Vec<Model::n> q;
  Vec<Model::nv> v;  // [νs; ṙ]
};

// One classical RK4 step of (q, v) with h: `stage(k, q_k, v_k, dq, dv)` evaluates the right-hand
// side at stage k = 0…3 and returns a status, so each caller decides how a stage is computed
// (the simulator's rotated sin and cos, the realism's friction) while the scheme exists once.
template <class Model, class Stage>
unsigned rk4(Vec<Model::n>& q, Vec<Model::nv>& v, double h, Stage&& stage) noexcept {
  Vec<Model::n> k1q, k2q, k3q, k4q;
  Vec<Model::nv> k1v, k2v, k3v, k4v;
  unsigned status = stage(0, q, v, k1q, k1v);
  const Vec<Model::n> q2 = q + 0.5 * h * k1q;
  const Vec<Model::nv> v2 = v + 0.5 * h * k1v;
  status |= stage(1, q2, v2, k2q, k2v);
  const Vec<Model::n> q3 = q + 0.5 * h * k2q;
  const Vec<Model::nv> v3 = v + 0.5 * h * k2v;
  status |= stage(2, q3, v3, k3q, k3v);
  const Vec<Model::n> q4 = q + h * k3q;
  const Vec<Model::nv> v4 = v + h * k3v;
  status |= stage(3, q4, v4, k4q, k4v);
  q += (h / 6.0) * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
  v += (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  return status;
}

// `evaluated`: w already holds every term at x (the control step has just computed them), so
// the first stage reuses them instead of evaluating again. The later stages take the angles' sin
// and cos rotated from those at x.q by their increments (pcdgen/angles.hpp), not computed anew.
// `at_first_stage(q, v, dv)`: called with the v̇ at x the first stage computed, while it is at
// hand (the traction check's), so that nobody copies it or computes it again.
struct NoFirstStageHook {
  template <class Q, class V, class DV>
  void operator()(const Q&, const V&, const DV&) const noexcept {}
};

template <class Model, class FirstStageHook = NoFirstStageHook>
unsigned rk4_step(const typename Model::Params& P, State<Model>& x, const Vec<Model::ni>& u, double h,
                  Workspace<Model>& w, bool evaluated = false, FirstStageHook&& at_first_stage = {}) noexcept {
  w.constants.at(P);  // the parameter terms of the stages, looked up once a step
  typename Model::AngleTrig computed, trig;
  const typename Model::AngleTrig* at_x = &w.trig;  // the angles' sin and cos at x.q
  return rk4<Model>(x.q, x.v, h,
                    [&](int k, const Vec<Model::n>& qk, const Vec<Model::nv>& vk, Vec<Model::n>& dq,
                        Vec<Model::nv>& dv) noexcept -> unsigned {
                      if (k == 0) {
                        unsigned status;
                        if (evaluated) {
                          status = reduced_dynamics_evaluated<Model>(P, vk, u, dq, dv, w);
                        } else {
                          angle_trig<Model>(qk, computed);
                          at_x = &computed;
                          status = stage_dynamics<Model>(P, computed, qk, vk, u, dq, dv, w);
                        }
                        at_first_stage(qk, vk, dv);
                        return status;
                      }
                      rotated_angle_trig<Model>(*at_x, x.q, qk, trig);  // x.q changes only after stage 3
                      return stage_dynamics<Model>(P, trig, qk, vk, u, dq, dv, w);
                    });
}

}  // namespace pcdgen
