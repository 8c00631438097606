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

// `evaluated`: w already holds every term at x (the control step has just computed them), so
// the first stage reuses them instead of evaluating again. The later stages take the angles' sin
// and cos rotated from those at x.q by their increments (pcdgen/angles.hpp), not computed anew.
// `first_stage`: where to keep the v̇ at x the first stage computed (the traction check's).
template <class Model>
unsigned rk4_step(const typename Model::Params& P, State<Model>& x, const Vec<Model::ni>& u, double h,
                  Workspace<Model>& w, bool evaluated = false, Vec<Model::nv>* first_stage = nullptr) noexcept {
  Vec<Model::n> k1q, k2q, k3q, k4q;
  Vec<Model::nv> k1v, k2v, k3v, k4v;
  w.constants.at(P);  // the parameter terms of the stages, looked up once a step
  typename Model::AngleTrig computed, trig;
  const typename Model::AngleTrig* at_x = &w.trig;  // the angles' sin and cos at x.q
  unsigned status;
  if (evaluated) {
    status = reduced_dynamics_evaluated<Model>(P, x.v, u, k1q, k1v, w);
  } else {
    angle_trig<Model>(x.q, computed);
    at_x = &computed;
    status = stage_dynamics<Model>(P, computed, x.q, x.v, u, k1q, k1v, w);
  }
  if (first_stage) *first_stage = k1v;
  const Vec<Model::n> q2 = x.q + 0.5 * h * k1q;
  const Vec<Model::nv> v2 = x.v + 0.5 * h * k1v;
  rotated_angle_trig<Model>(*at_x, x.q, q2, trig);
  status |= stage_dynamics<Model>(P, trig, q2, v2, u, k2q, k2v, w);
  const Vec<Model::n> q3 = x.q + 0.5 * h * k2q;
  const Vec<Model::nv> v3 = x.v + 0.5 * h * k2v;
  rotated_angle_trig<Model>(*at_x, x.q, q3, trig);
  status |= stage_dynamics<Model>(P, trig, q3, v3, u, k3q, k3v, w);
  const Vec<Model::n> q4 = x.q + h * k3q;
  const Vec<Model::nv> v4 = x.v + h * k3v;
  rotated_angle_trig<Model>(*at_x, x.q, q4, trig);
  status |= stage_dynamics<Model>(P, trig, q4, v4, u, k4q, k4v, w);
  x.q += (h / 6.0) * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
  x.v += (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  return status;
}

}  // namespace pcdgen
