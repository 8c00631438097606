// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// Closed-loop simulation: sampled control with zero-order hold, RK4 between samples, PBVC or
// PBSC supervision (the cancellation baseline of eq. 32 runs under PBVC's), actuators between
// controller and plant, a logged row per sample (CSV by default), and a summary of how the run
// ended.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pcdgen/actuators.hpp"
#include "pcdgen/control_step.hpp"
#include "pcdgen/controller.hpp"
#include "pcdgen/csv_logger.hpp"
#include "pcdgen/integrator.hpp"
#include "pcdgen/realism.hpp"
#include "pcdgen/traction.hpp"

namespace pcdgen {

struct SimulationSettings {
  Controller controller = Controller::pbvc;
  double t_final = 20;
  double dt = 1e-3;               // integration step
  double control_period = 0;      // 0: control at every integration step
  SwitchingThresholds pbsc;       // Theorem 3: set it from the generated Gains::pbsc_thresholds
  RealismSettings realism;        // Sec. V-D effects; off by default
  RobustnessSettings robustness;  // Sec. IV-D controllers and the plant's inertial-parameter error
  bool progress = false;          // print progress to stderr
  bool actuators = true;          // apply the model's actuation.actuators (false: ideal actuators)
  // Faults that stop the run, reported with their time and state instead of a log of garbage:
  double divergence_bound = 1e6;  // the largest |q_i| or |v_i| that is not divergence
  double constraint_tolerance = 1e-6;  // ‖As ṡ‖ ≤ tol · max(1, ‖As‖‖ṡ‖); the reduced dynamics keep it ~1e-16
};

// One input over the logged samples: peak |u| commanded and applied, peak motor speed |G·ω|, and
// the fraction of samples at which the actuator clipped the (delayed, lagged) command.
struct InputSummary {
  double peak_u_cmd = 0, peak_u = 0, peak_speed = 0;
  int limited_samples = 0;
  double limited_fraction = 0;
};

struct SimulationSummary {
  bool converged = false;  // the stopping criterion fired and no status flag was raised
  double t_stop = -1;
  double t_end = 0;
  double phi_s_final = 0, kappa_s_final = 0, error_final = 0, error_s_final = 0, error_r_final = 0;
  double error_r_max = 0;              // the largest |r_i − r_d,i| (wrapped for angles): a heading error, in radians
  double max_constraint_residual = 0;  // max ‖As ṡ‖ over the samples
  unsigned status = status_ok;
  double status_time = -1;               // first time a status flag was raised
  double stop_phi = 0;                   // the level ε2 of the stopping rule of the controller run (ϕs ≤ stop_phi)
  std::vector<double> theta_hat_final;   // the controller's θ̂ at the end (adaptive PBVC: its estimate)
  std::vector<double> plant_parameters;  // the plant's parameters (in Params order), when they differ from P
  double peak_sliding = 0;               // the robust PBSC's largest η‖ṙ‖
  EventLog switches;                     // PBSC switching instants with ϕs there and the conditions of Th. 3
  // A PBSC run that ended without stopping: Theorem 3's conditions at its last state.
  bool pbsc_unfinished = false;
  SwitchEvent pbsc_final;
  long switch_blocked = 0;  // samples where 1)-3) held but no manifold satisfied (28)
  int samples = 0;
  std::vector<InputSummary> inputs;  // per input (sized once, before the loop)
  // The fault that stopped the run (status_non_finite, status_singular_inertia, status_diverged or
  // status_constraint_drift; status_ok if none): the sample time, the state (q, v) there, which is
  // the last state known finite, and the measured value against its limit (divergence: max |q_i|,
  // |v_i|; drift: ‖As ṡ‖; 0 for the others). The CSV ends at the last sample whose row is finite.
  unsigned fault = status_ok;
  double fault_time = -1, fault_value = 0, fault_limit = 0;
  std::vector<double> fault_q, fault_v;
  // The spec's traction block: the samples where a contact needs more than μN (traction.hpp).
  TractionSummary traction;
};

// max(‖q‖∞, ‖v‖∞): what the divergence bound limits.
template <class Model>
double state_size(const State<Model>& x) noexcept {
  return std::max(x.q.template lpNorm<Eigen::Infinity>(), x.v.template lpNorm<Eigen::Infinity>());
}

template <class Model>
bool row_is_finite(const SampleRow<Model>& r) noexcept {
  return r.q.allFinite() && r.dq.allFinite() && r.v.allFinite() && r.tau.allFinite() && r.c.us.allFinite() &&
         r.c.ur.allFinite() && r.c.u.allFinite() && r.u_cmd.allFinite() && r.omega.allFinite() &&
         std::isfinite(r.m.phi_s) && std::isfinite(r.m.kappa_s) && std::isfinite(r.m.V_s);
}

// Records the fault that stops the run, at sample time t with the state x.
template <class Model>
void record_fault(SimulationSummary& summary, unsigned fault, double t, const State<Model>& x, double value = 0,
                  double limit = 0) {
  summary.fault = fault;
  summary.fault_time = t;
  summary.fault_value = value;
  summary.fault_limit = limit;
  summary.fault_q.assign(x.q.data(), x.q.data() + Model::n);
  summary.fault_v.assign(x.v.data(), x.v.data() + Model::nv);
}

// What one run works in, allocated once before the loop: for a large system (256 robots) the
// fixed-size vectors and the supervisor's scratch take megabytes, too much to keep on the stack.
template <class Model>
struct SimulationBuffers {
  ControlLoop<Model> loop;      // the controller, as a robot runs it (controller.hpp)
  Workspace<Model> w, scratch;  // the plant's terms at the sample's state; the actuators' speeds
  DistanceScratch<Model> distance;
  typename Model::ConstraintMatrix A_s;
  TractionMonitor<Model> traction;
};

// `log` is any logger with header() and row(const SampleRow<Model>&), both const: the CSV writer by
// default, or the Python binding's recorder into NumPy arrays (python_binding.hpp).
template <class Model, class Logger = CsvLogger<Model>>
SimulationSummary simulate(const typename Model::Params& P, const typename Model::Gains& G, State<Model> x,
                           const SimulationSettings& settings, const Logger& log) {
  // The front ends refuse such settings first; a direct caller gets the same words, never a
  // sample count that overflowed.
  if (const std::string problem = run_length_problem(settings.t_final, settings.dt, settings.control_period);
      !problem.empty())
    throw std::invalid_argument("simulate: " + problem);
  SimulationSummary summary;
  const auto buffers = std::make_unique<SimulationBuffers<Model>>();
  Workspace<Model>& w = buffers->w;
  ControlLoop<Model>& loop = buffers->loop;
  const RealismSettings& real = settings.realism;
  // The plant may differ from the nominal model the controller uses: realism's spread of every
  // parameter, and a robustness study's error of the uncertain ones.
  typename Model::Params plant = real.enabled ? perturbed_parameters<Model>(P, real.parameter_spread, real.seed) : P;
  const double inertia_error = settings.robustness.inertia_error;
  if (inertia_error > 0) apply_inertia_error<Model>(plant, inertia_error, real.seed);
  const bool plant_differs = real.enabled || inertia_error > 0;
  if (plant_differs)
    for (int i = 0; i < Model::parameter_count; ++i) summary.plant_parameters.push_back(Model::parameter(plant, i));
  const RealismSettings plant_effects = real.enabled ? real : RealismSettings{};  // friction with realism only
  Sensor<Model> sensor(real);
  const double period = settings.control_period > 0 ? settings.control_period : settings.dt;
  const int substeps = std::max(1, static_cast<int>(std::lround(period / settings.dt)));
  const double h = period / substeps;
  // The controller sees the plant's q and q̇ (measured, with realism) and nothing else. The
  // actuator bank below models the actuators, so the controller's own limit is off.
  typename ControlLoop<Model>::Config controller;
  controller.controller = settings.controller;
  controller.parameters = P;
  controller.custom_gains = true;
  controller.gains = G;
  controller.thresholds = settings.pbsc;
  controller.robustness = settings.robustness;
  controller.period = period;
  controller.max_gap = unlimited;
  controller.limit_commands = false;
  // The plant goes where it goes; a shape outside the spec's bounds is logged, not refused.
  controller.r_lower.setConstant(-unlimited);
  controller.r_upper.setConstant(unlimited);
  loop.configure(controller);
  // The plant's terms at x (q̇ = S v in w.dq, B, τ0): what its sensors read, what its actuators
  // act through, and the first stage of its RK4 step.
  evaluate_terms<Model>(plant, x.q, x.v, w);
  loop.activate(0.0, x.q, w.dq);
  const long samples = static_cast<long>(std::floor(settings.t_final / period + 1e-9));
  log.header();
  SampleRow<Model> row;
  // The actuators between controller and plant; the realism u_max is one more torque limit.
  ActuatorBank<Model::ni> actuators(settings.actuators ? model_actuators<Model>() : std::array<Actuator, Model::ni>{},
                                    real.enabled ? real.u_max : unlimited);
  const bool reapply = actuators.varies_within_sample(), need_omega = actuators.needs_velocity();
  std::array<bool, Model::ni> limited{};
  summary.inputs.assign(Model::ni, InputSummary{});
  int last_percent = -1;
  for (long k = 0; k <= samples; ++k) {
    const double t = k * period;
    unsigned status = status_ok;
    Vec<Model::ni> u_cmd;
    if (k > 0) evaluate_terms<Model>(plant, x.q, x.v, w);
    if (real.enabled) {
      // The controller sees measured poses and differentiated velocities; the log shows the truth.
      const Vec<Model::n> seen = sensor.measure(x.q);
      loop.update(t, seen, sensor.differentiate(seen, period), u_cmd);
    } else {
      loop.update(t, x.q, w.dq, u_cmd);
    }
    status |= loop.step_status();
    row = loop.sample();
    row.q = x.q;  // the log shows the plant's state
    row.v = x.v;
    row.dq = w.dq;
    if (plant_differs) row.m = measure<Model>(plant, G, x.q, x.v, w);  // the log's measures are the plant's
    // Commanded → delay → lag → torque range at the plant's joint velocities → applied.
    row.u_cmd = u_cmd;
    pattern_transpose_times(w.B, row.dq, row.omega);  // w: B and τ0 of the plant at x
    actuators.command(row.u_cmd);
    actuators.apply(row.omega, row.c.u, limited);
    pattern_times(w.B, row.c.u, row.tau);
    row.tau += w.tau0;
    // Faults at the sample: the state itself, the logged values, the constraint.
    Model::constraint(plant, x.q, buffers->A_s);
    double drift_scale = 1;
    const double residual = constraint_residual<Model>(buffers->A_s, row.dq, drift_scale);
    const double drift_limit = settings.constraint_tolerance * drift_scale;
    const double size = state_size<Model>(x);
    const bool row_finite = row_is_finite(row);
    unsigned fault = status_ok;
    if (!x.q.allFinite() || !x.v.allFinite() || !row_finite) {
      fault = status_non_finite;  // e.g. an input that overflowed
      record_fault<Model>(summary, fault, t, x);
    } else if (size > settings.divergence_bound) {
      fault = status_diverged;
      record_fault<Model>(summary, fault, t, x, size, settings.divergence_bound);
    } else if (residual > drift_limit) {
      fault = status_constraint_drift;
      record_fault<Model>(summary, fault, t, x, residual, drift_limit);
    }
    status |= fault;
    if (row_finite) {  // the CSV holds finite rows only
      log.row(row);
      ++summary.samples;
      for (int i = 0; i < Model::ni; ++i) {
        InputSummary& in = summary.inputs[i];
        in.peak_u_cmd = std::max(in.peak_u_cmd, std::abs(row.u_cmd(i)));
        in.peak_u = std::max(in.peak_u, std::abs(row.c.u(i)));
        in.peak_speed = std::max(in.peak_speed, motor_speed(actuators.actuator(i), row.omega(i)));
        in.limited_samples += limited[i] ? 1 : 0;
      }
      summary.max_constraint_residual = std::max(summary.max_constraint_residual, residual);
      summary.peak_sliding = std::max(summary.peak_sliding, row.sliding);
    }
    // Faults in the step from t (non-finite, singular inertia, divergence) are reported at t with
    // the state the step started from: the last one finite and within the bound, the CSV's last row.
    const State<Model> before = x;
    unsigned step_status = status_ok;
    double step_size = 0;
    const bool step = k < samples && fault == status_ok;
    // The ideal plant's first RK4 stage is v̇ at the sample under the applied inputs: what the
    // traction check needs, kept instead of computed again.
    Vec<Model::nv>* first_stage = HasTraction<Model> && step && !plant_differs ? &buffers->traction.dv : nullptr;
    if (step) {
      Vec<Model::ni> u = row.c.u, omega = row.omega;
      for (int j = 0; j < substeps; ++j) {
        // A lag or a speed-dependent limit changes the applied input within the sample: it is
        // re-applied at each integration step and held over it.
        if (j > 0 && reapply) {
          if (need_omega) joint_velocities<Model>(plant, x.q, x.v, buffers->scratch, omega);
          actuators.apply(omega, u, limited);
        }
        step_status |= plant_differs
                           ? plant_rk4_step<Model>(plant, plant_effects, x.q, x.v, u, h, buffers->scratch)
                           : rk4_step<Model>(P, x, u, h, w, /*evaluated=*/j == 0, j == 0 ? first_stage : nullptr);
        actuators.advance(h);
        step_size = state_size<Model>(x);
        if (!(step_status & (status_non_finite | status_singular_inertia)) && step_size > settings.divergence_bound)
          step_status |= status_diverged;
        if (step_status & (status_non_finite | status_singular_inertia | status_diverged)) break;
      }
    }
    // The contact forces at the sample, once per sample (traction.hpp), at the state the row
    // logged. Otherwise (realism's plant, the last sample, a fault) v̇ from the terms at that state,
    // which w still holds; realism's friction is then not in the contact force.
    if (row_finite) {
      if (first_stage)
        buffers->traction.sample(plant, before.q, before.v, *first_stage, row.c.u, t, summary.traction);
      else
        buffers->traction.at_sample(plant, before.q, before.v, row.c.u, t, w, summary.traction);
    }
    status |= step_status;
    if (status != status_ok && summary.status == status_ok) summary.status_time = t;
    summary.status |= status;
    if (fault != status_ok) break;
    if (step_status & (status_non_finite | status_singular_inertia | status_diverged)) {
      if (step_status & status_non_finite)
        record_fault<Model>(summary, status_non_finite, t, before);
      else if (step_status & status_singular_inertia)
        record_fault<Model>(summary, status_singular_inertia, t, before);
      else
        record_fault<Model>(summary, status_diverged, t, before, step_size, settings.divergence_bound);
      x = before;  // the final measures are those of the last good state
      break;
    }
    if (settings.progress) {
      const int percent = static_cast<int>(100.0 * k / std::max(1L, samples));
      if (percent != last_percent)
        std::fprintf(stderr, "\r  %s: t = %.2f / %.2f s (%d%%)", Model::name, t, settings.t_final, percent);
      last_percent = percent;
    }
  }
  if (settings.progress) std::fputc('\n', stderr);
  summary.t_end = row.t;
  if (!row_is_finite(row) || summary.fault != status_ok) {  // the final measures are those of x
    evaluate_terms<Model>(plant, x.q, x.v, w);
    row.m = measure<Model>(plant, G, x.q, x.v, w);
  }
  summary.phi_s_final = row.m.phi_s;
  summary.kappa_s_final = row.m.kappa_s;
  summary.error_s_final = potential_error<Model>(P, G, x.q, buffers->distance);
  const ControllerState<Model>& cs = loop.state();
  const Vec<Model::n>& target = pbvc_supervised(settings.controller) ? cs.target_pbvc : cs.target_pbsc;
  double er2 = 0;
  for (int i = 0; i < Model::nr; ++i) {
    if (!shape_regulated<Model>(i)) continue;  // a free coordinate has no target to miss
    const double e = shape_error<Model>(x.q, i, target(Model::ns + i));
    er2 += e * e;
    summary.error_r_max = std::max(summary.error_r_max, std::abs(e));
  }
  summary.error_r_final = std::sqrt(er2);
  summary.error_final = std::sqrt(summary.error_s_final * summary.error_s_final + er2);
  summary.t_stop = pbvc_supervised(settings.controller) ? cs.pbvc.t_stop : cs.pbsc.t_stop;
  summary.stop_phi = pbvc_supervised(settings.controller) ? G.pbvc_stop.phi : G.pbsc_stop.phi;
  for (int k = 0; k < Model::uncertain_count; ++k) summary.theta_hat_final.push_back(cs.adaptation.theta_hat(k));
  summary.switches = cs.pbsc.switches;
  if (!pbvc_supervised(settings.controller) && !cs.pbsc.stopped) {
    summary.pbsc_unfinished = true;
    summary.pbsc_final = pbsc_conditions<Model>(cs.pbsc, P, G, summary.t_end, x.q, x.v, row.m, buffers->distance);
  }
  summary.switch_blocked = cs.pbsc.blocked;
  summary.converged = summary.t_stop >= 0 && summary.status == status_ok;
  buffers->traction.finish(summary.traction);
  for (auto& in : summary.inputs)
    in.limited_fraction = static_cast<double>(in.limited_samples) / std::max(1, summary.samples);
  return summary;
}

}  // namespace pcdgen
