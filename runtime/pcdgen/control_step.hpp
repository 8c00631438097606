// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// One control sample, without I/O, allocation or exceptions: the supervisor (PBVC's reference and
// stopping rule, or PBSC's switching rule of Theorem 3), the control laws (19) and (24)/(25), the
// baseline (32) and the controllers of Sec. IV-D, and the allocation of (us, ur) to the inputs.
// The simulator (simulation.hpp) and the deployable controller (controller.hpp) both call it.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <array>

#include "pcdgen/actuators.hpp"
#include "pcdgen/control.hpp"
#include "pcdgen/integrator.hpp"
#include "pcdgen/least_squares.hpp"
#include "pcdgen/robust_control.hpp"
#include "pcdgen/settings.hpp"
#include "pcdgen/supervisors.hpp"

namespace pcdgen {

// cancellation: the feedback-linearising baseline of eq. (32) (Sec. IV-D), with PBVC's supervisor,
// reference, gains and stopping criterion, so that a comparison with PBVC is like for like.
// adaptive_pbvc: PBVC with Q̂sr ṙ at an adapted θ̂ (Sec. IV-D, eq. 33); robust_pbsc: PBSC with the
// sliding-mode term −η‖ṙ‖ sgn(νs), then sat(νs/φ) once r has settled (Sec. IV-D).
enum class Controller { pbvc, pbsc, cancellation, adaptive_pbvc, robust_pbsc };

// Whether the controller runs under the PBVC supervisor (reference ro, stopping rule, t_stop, target).
constexpr bool pbvc_supervised(Controller c) noexcept { return c != Controller::pbsc && c != Controller::robust_pbsc; }

// Whether the controller needs the uncertain parameters' structure (Model::uncertainty_available).
constexpr bool uses_uncertainty(Controller c) noexcept {
  return c == Controller::adaptive_pbvc || c == Controller::robust_pbsc;
}

// The generated Model::controller_gains() set: 0 = PBVC's (also the baseline's), 1 = PBSC's.
constexpr int gain_set(Controller c) noexcept { return pbvc_supervised(c) ? 0 : 1; }

// One control sample as the simulator logs it (a CSV row, a Python recording's row): the state,
// the measures, σ, the laws' output and what the actuators made of it.
template <class Model>
struct SampleRow {
  double t = 0;
  Vec<Model::n> q, dq;
  Vec<Model::n> tau;  // B u + τ0 of the applied u: simulate() writes it, control_step() does not
  Vec<Model::nv> v;
  Measures m;
  int sigma;
  ControlOutput<Model> c;     // c.u: the applied input (after the actuators)
  Vec<Model::ni> u_cmd;       // the controller's input
  Vec<Model::ni> omega;       // each input's joint velocity Bᵀq̇
  ThetaVec<Model> theta_hat;  // the controller's θ̂ (the adaptive PBVC's estimate; else the nominal θ)
  double sliding = 0;         // the robust PBSC's η‖ṙ‖ (0 for the other controllers)
};

// The generated model's actuators; ideal ones for headers generated before actuation.actuators.
template <class Model>
std::array<Actuator, Model::ni> model_actuators() noexcept {
  if constexpr (requires { Model::actuators; })
    return Model::actuators;
  else
    return {};
}

// Each input's joint velocity ω = Bᵀq̇ at (q, v), with w's kinematics and B evaluated there.
template <class Model>
void joint_velocities(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                      Workspace<Model>& w, Vec<Model::ni>& omega) noexcept {
  Model::kinematics(P, q, w.kin);
  pattern_times(w.kin.S, v, w.dq);
  Model::actuation(P, q, w.B, w.tau0);
  pattern_transpose_times(w.B, w.dq, omega);
}

// One control sample: supervisor, control laws (19) and (24)/(25) or the baseline (32), allocation.
// Allocation-free.
template <class Model>
struct ControllerState {
  PbvcSupervisor<Model> pbvc;
  PbscSupervisor<Model> pbsc;
  Vec<Model::n> target_pbvc, target_pbsc;
  // Sec. IV-D: the estimate θ̂ (started at P on the first sample), the regressor at the sample,
  // the settings, and the period over which θ̂' is integrated (the control period).
  Adaptation<Model> adaptation;
  bool adaptation_started = false;
  Regressor<Model> regressor;
  RobustnessSettings robustness;
  double period = 1e-3;
};

template <class Model>
unsigned control_step(const typename Model::Params& P, const typename Model::Gains& G, Controller which, double t,
                      const State<Model>& x, Workspace<Model>& w, ControllerState<Model>& cs,
                      SampleRow<Model>& row) noexcept {
  evaluate_terms<Model>(P, x.q, x.v, w);
  row.t = t;
  row.q = x.q;
  row.v = x.v;
  row.dq = w.dq;
  row.m = measure<Model>(P, G, x.q, x.v, w);
  Vec<Model::ns> grad;
  Model::phi_s_gradient(P, G, x.q, grad);
  if (!cs.adaptation_started) {
    cs.adaptation.start(P, cs.robustness.adaptation_gain);
    cs.adaptation_started = true;
  }
  row.theta_hat = cs.adaptation.theta_hat;  // the θ̂ this sample's us uses
  row.sliding = 0;
  if (uses_uncertainty(which)) evaluate_regressor<Model>(P, x.q, x.v, cs.regressor);
  if (pbvc_supervised(which)) {
    Vec<Model::nr> ro, dro, ddro;
    cs.pbvc.reference(P, G, t, x.q, row.m, cs.target_pbvc.template tail<Model::nr>(), ro, dro, ddro);
    if (which == Controller::cancellation) {
      control_cancellation<Model>(G, x.q, x.v, w, grad, ro, dro, ddro, row.c.us, row.c.ur);
    } else {
      control_us<Model>(G, x.v, w, grad, row.c.us);
      if (which == Controller::adaptive_pbvc) {
        row.c.us += cs.adaptation.correction(cs.regressor);  // Q̂sr ṙ at θ̂, eq. (33)
        cs.adaptation.adapt(cs.regressor, x.v, cs.period);   // θ̂ for the next sample
      }
      control_ur_pbvc<Model>(G, x.q, x.v, w, ro, dro, ddro, row.c.ur);
    }
    row.sigma = cs.pbvc.sigma();
  } else {
    control_us<Model>(G, x.v, w, grad, row.c.us);
    if (which == Controller::robust_pbsc) {
      const double eta = cs.robustness.sliding_gain >= 0
                             ? cs.robustness.sliding_gain
                             : sliding_gain_bound<Model>(cs.regressor, cs.adaptation.theta_hat);
      row.sliding = add_sliding_term<Model>(eta, x.v, cs.pbsc.settings.eps_dr, cs.robustness.sliding_layer, row.c.us);
    }
    cs.pbsc.update(P, G, t, x.q, x.v, row.m, cs.target_pbsc.template tail<Model::nr>());
    control_ur_pbsc<Model>(G, x.q, x.v, w, cs.pbsc.r_ref, row.c.ur);
    row.sigma = cs.pbsc.sigma + 1;
  }
  // row.tau is left to the caller: simulate() forms τ = B u + τ0 of the input the actuators
  // apply, after them, and a τ of the commanded input here would only be overwritten.
  return allocate<Model>(P, x.q, w, row.c);
}

// v = [νs; ṙ] from a velocity estimate q̇: the least-squares solution of S(q) v = q̇, through S's
// pattern (least_squares.hpp); k is scratch. Allocation-free.
template <class Model>
Vec<Model::nv> shape_velocity(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::n>& qdot,
                              typename Model::Kinematics& k) noexcept {
  Model::kinematics(P, q, k);
  const auto S = [&](const Vec<Model::nv>& v, Vec<Model::n>& out) { pattern_times(k.S, v, out); };
  const auto S_transpose = [&](const Vec<Model::n>& y, Vec<Model::nv>& out) { pattern_transpose_times(k.S, y, out); };
  Vec<Model::nv> v;
  min_norm_least_squares<Model::n, Model::nv>(S, S_transpose, qdot, v);
  return v;
}

// ‖As ṡ‖ and the scale it is judged against, max(1, ‖As‖‖ṡ‖) (Frobenius norm of As).
template <class Model>
double constraint_residual(const typename Model::ConstraintMatrix& A_s, const Vec<Model::n>& dq,
                           double& scale) noexcept {
  const auto s_dot = dq.template head<Model::ns>();
  Vec<Model::p> As_sdot;
  pattern_times(A_s, s_dot, As_sdot);
  scale = std::max(1.0, A_s.norm() * s_dot.norm());
  return As_sdot.norm();
}

}  // namespace pcdgen
