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
  bool progress = false;          // tell the logger the run's progress (LogsProgress)
  bool actuators = true;          // apply the model's actuation.actuators (false: ideal actuators)
  // > 0: the controller's traction-limited command (ControlLoop::Config::traction_margin), for
  // models with a traction block; 0: off. Settings built here start off; the simulator's
  // (default_simulator_command<Model>()) start from the spec's traction.command_margin, as
  // ControlLoop::Config does.
  double traction_margin = 0;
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
  // The obstacle rule (supervisors.hpp): switches taken with no clear path in W (the fallback), and
  // the manifolds it passed over at the switches.
  long switch_fallbacks = 0, switch_refused_candidates = 0;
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
  // The traction-limited command's scaling (margin 0: off).
  TractionLimitSummary traction_limit;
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

// The controller as a simulated plant runs it: the run's gains, thresholds and period, no gap
// limit, and no bounds on the shape (the plant goes where it goes: a shape outside the spec's
// bounds is logged, not refused). Its own command limit is off; a plant with its own actuator
// model sets it as it needs.
template <class Model>
typename ControlLoop<Model>::Config simulated_controller(const typename Model::Params& P,
                                                         const typename Model::Gains& G,
                                                         const SimulationSettings& settings, double period) {
  typename ControlLoop<Model>::Config c;
  c.controller = settings.controller;
  c.parameters = P;
  c.custom_gains = true;
  c.gains = G;
  c.thresholds = settings.pbsc;
  c.robustness = settings.robustness;
  c.period = period;
  c.max_gap = unlimited;
  c.limit_commands = false;
  // The scale is of the command the actuators pass: with it on, the loop clips first (to the
  // actuators' ranges at the measured speed) and the actuators then have nothing left to clip but
  // what their lag, delay or the realism's u_max change.
  if constexpr (HasTraction<Model>) {
    c.traction_margin = settings.traction_margin;
    if (settings.traction_margin > 0) c.limit_commands = settings.actuators;
  }
  c.r_lower.setConstant(-unlimited);
  c.r_upper.setConstant(unlimited);
  return c;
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

// A logger may take the run's progress: progress(system, t, t_final, percent) after each sample
// and progress_end() after the last (CsvLogger writes them to its progress stream, if any).
template <class Logger>
concept LogsProgress = requires(const Logger& log) {
  log.progress("", 0.0, 0.0, 0);
  log.progress_end();
};

// One closed-loop run, in passes per sample: sample (the plant's terms at x, the controller's
// command, the actuators: the logged row), the faults at the sample, the row into the log and the
// summary, integrate (RK4 over the sample under the held inputs), the traction check, the faults
// of the step; finish (the summary's final measures).
template <class Model, class Logger>
class SimulationRun {
 public:
  SimulationRun(const typename Model::Params& P, const typename Model::Gains& G, const State<Model>& x,
                const SimulationSettings& settings, const Logger& log)
      : P_(P),
        G_(G),
        x_(x),
        settings_(settings),
        log_(log),
        buffers_(std::make_unique<SimulationBuffers<Model>>()),
        plant_(plant_parameters(P, settings)),
        plant_differs_(settings.realism.enabled || settings.robustness.inertia_error > 0),
        plant_effects_(settings.realism.enabled ? settings.realism : RealismSettings{}),  // friction with realism only
        sensor_(settings.realism),
        period_(settings.control_period > 0 ? settings.control_period : settings.dt),
        substeps_(std::max(1, static_cast<int>(std::lround(period_ / settings.dt)))),
        h_(period_ / substeps_),
        samples_(static_cast<long>(std::floor(settings.t_final / period_ + 1e-9))),
        // The actuators between controller and plant; the realism u_max is one more torque limit.
        actuators_(settings.actuators ? model_actuators<Model>() : std::array<Actuator, Model::ni>{},
                   settings.realism.enabled ? settings.realism.u_max : unlimited) {
    if (plant_differs_)
      for (int i = 0; i < Model::parameter_count; ++i) summary_.plant_parameters.push_back(Model::parameter(plant_, i));
    summary_.inputs.assign(Model::ni, InputSummary{});
    buffers_->traction.prepare(plant_);  // plant_ is fixed for the run
  }

  SimulationSummary run() {
    start();
    for (long k = 0; k <= samples_; ++k) {
      const double t = k * period_;
      unsigned status = sample(k, t);
      const SampleFaults at_sample = sample_faults(t);
      status |= at_sample.fault;
      if (at_sample.row_finite) record(at_sample.residual);  // the CSV holds finite rows only
      // Faults in the step from t are reported at t with the state the step started from: the last
      // one finite and within the bound, the CSV's last row.
      const State<Model> before = x_;
      const bool step = k < samples_ && at_sample.fault == status_ok;
      // The ideal plant's first RK4 stage is v̇ at the sample under the applied inputs: what the
      // traction check needs, which it takes there instead of computing it again.
      const bool check_in_step = HasTraction<Model> && step && !plant_differs_ && at_sample.row_finite;
      double step_size = 0;
      const unsigned step_status = step ? integrate(check_in_step, t, step_size) : status_ok;
      // Otherwise (realism's plant, the last sample, a fault) v̇ from the terms at that state, which
      // w still holds; realism's friction is then not in the contact force.
      if (at_sample.row_finite && !check_in_step)
        buffers_->traction.at_sample(plant_, before.q, before.v, row_.c.u, t, buffers_->w, summary_.traction);
      status |= step_status;
      if (status != status_ok && summary_.status == status_ok) summary_.status_time = t;
      summary_.status |= status;
      if (at_sample.fault != status_ok) break;
      if (step_fault(step_status, t, before, step_size)) break;
      progress(k, t);
    }
    if constexpr (LogsProgress<Logger>)
      if (settings_.progress) log_.progress_end();
    return finish();
  }

 private:
  // The plant may differ from the nominal model the controller uses: realism's spread of every
  // parameter, and a robustness study's error of the uncertain ones.
  static typename Model::Params plant_parameters(const typename Model::Params& P, const SimulationSettings& settings) {
    const RealismSettings& real = settings.realism;
    typename Model::Params plant = real.enabled ? perturbed_parameters<Model>(P, real.parameter_spread, real.seed) : P;
    if (settings.robustness.inertia_error > 0)
      apply_inertia_error<Model>(plant, settings.robustness.inertia_error, real.seed);
    return plant;
  }

  // The controller sees the plant's q and q̇ (measured, with realism) and nothing else. The
  // actuator bank models the actuators, so the controller's own limit is off.
  void start() {
    buffers_->loop.configure(simulated_controller<Model>(P_, G_, settings_, period_));
    // The plant's terms at x (q̇ = S v in w.dq, B, τ0): what its sensors read, what its actuators
    // act through, and the first stage of its RK4 step.
    evaluate_terms<Model>(plant_, x_.q, x_.v, buffers_->w);
    buffers_->loop.activate(0.0, x_.q, buffers_->w.dq);
    log_.header();
  }

  // Sample: the controller's command at t from the plant's (measured) state, and the row: the
  // plant's state, commanded → delay → lag → torque range at the plant's joint velocities →
  // applied, τ. Returns the controller's status.
  unsigned sample(long k, double t) {
    Workspace<Model>& w = buffers_->w;
    ControlLoop<Model>& loop = buffers_->loop;
    Vec<Model::ni> u_cmd;
    if (k > 0) evaluate_terms<Model>(plant_, x_.q, x_.v, w);
    unsigned control = control_ok;
    if (settings_.realism.enabled) {
      // The controller sees measured poses and differentiated velocities; the log shows the truth.
      const Vec<Model::n> seen = sensor_.measure(x_.q);
      control = loop.update(t, seen, sensor_.differentiate(seen, period_), u_cmd);
    } else {
      control = loop.update(t, x_.q, w.dq, u_cmd);
    }
    if (loop.config().traction_margin > 0 && !(control & control_refused))
      summary_.traction_limit.add(loop.traction_scale(), control & control_traction_infeasible, t);
    const unsigned status = loop.step_status();
    row_ = loop.sample();
    row_.q = x_.q;  // the log shows the plant's state
    row_.v = x_.v;
    row_.dq = w.dq;
    if (plant_differs_) row_.m = measure<Model>(plant_, G_, x_.q, x_.v, w);  // the log's measures are the plant's
    row_.u_cmd = u_cmd;
    pattern_transpose_times(w.B, row_.dq, row_.omega);  // w: B and τ0 of the plant at x
    actuators_.command(row_.u_cmd);
    actuators_.apply(row_.omega, row_.c.u, limited_);
    for (int i = 0; i < Model::ni; ++i) limited_[i] = limited_[i] || loop.limited(i);  // the loop's own clip
    pattern_times(w.B, row_.c.u, row_.tau);
    row_.tau += w.tau0;
    return status;
  }

  struct SampleFaults {
    unsigned fault = status_ok;
    bool row_finite = false;
    double residual = 0;  // ‖As ṡ‖
  };

  // Faults at the sample: the state itself, the logged values, the constraint.
  SampleFaults sample_faults(double t) {
    SampleFaults f;
    Model::constraint(plant_, x_.q, buffers_->A_s);
    double drift_scale = 1;
    f.residual = constraint_residual<Model>(buffers_->A_s, row_.dq, drift_scale);
    const double drift_limit = settings_.constraint_tolerance * drift_scale;
    const double size = state_size<Model>(x_);
    f.row_finite = row_is_finite(row_);
    if (!x_.q.allFinite() || !x_.v.allFinite() || !f.row_finite) {
      f.fault = status_non_finite;  // e.g. an input that overflowed
      record_fault<Model>(summary_, f.fault, t, x_);
    } else if (size > settings_.divergence_bound) {
      f.fault = status_diverged;
      record_fault<Model>(summary_, f.fault, t, x_, size, settings_.divergence_bound);
    } else if (f.residual > drift_limit) {
      f.fault = status_constraint_drift;
      record_fault<Model>(summary_, f.fault, t, x_, f.residual, drift_limit);
    }
    return f;
  }

  // The row into the log, and its peaks into the summary.
  void record(double residual) {
    log_.row(row_);
    ++summary_.samples;
    for (int i = 0; i < Model::ni; ++i) {
      InputSummary& in = summary_.inputs[i];
      in.peak_u_cmd = std::max(in.peak_u_cmd, std::abs(row_.u_cmd(i)));
      in.peak_u = std::max(in.peak_u, std::abs(row_.c.u(i)));
      in.peak_speed = std::max(in.peak_speed, motor_speed(actuators_.actuator(i), row_.omega(i)));
      in.limited_samples += limited_[i] ? 1 : 0;
    }
    summary_.max_constraint_residual = std::max(summary_.max_constraint_residual, residual);
    summary_.peak_sliding = std::max(summary_.peak_sliding, row_.sliding);
  }

  // Integrate: RK4 over the sample under the applied inputs, held over each integration step; stops
  // at the first step that is not finite, meets a singular inertia or diverges.
  // check_traction: the traction check at the first stage (the sample's state, t).
  unsigned integrate(bool check_traction, double t, double& step_size) {
    unsigned status = status_ok;
    Vec<Model::ni> u = row_.c.u, omega = row_.omega;
    const bool reapply = actuators_.varies_within_sample(), need_omega = actuators_.needs_velocity();
    for (int j = 0; j < substeps_; ++j) {
      // A lag or a speed-dependent limit changes the applied input within the sample: it is
      // re-applied at each integration step and held over it.
      if (j > 0 && reapply) {
        if (need_omega) joint_velocities<Model>(plant_, x_.q, x_.v, buffers_->scratch, omega);
        actuators_.apply(omega, u, limited_);
      }
      const bool check = check_traction && j == 0;
      const auto at_first_stage = [&](const Vec<Model::n>& q, const Vec<Model::nv>& v, const Vec<Model::nv>& dv) {
        if (check) buffers_->traction.sample(plant_, q, v, dv, row_.c.u, t, summary_.traction);
      };
      status |= plant_differs_ ? plant_rk4_step<Model>(plant_, plant_effects_, x_.q, x_.v, u, h_, buffers_->scratch)
                               : rk4_step<Model>(P_, x_, u, h_, buffers_->w, /*evaluated=*/j == 0, at_first_stage);
      actuators_.advance(h_);
      step_size = state_size<Model>(x_);
      if (!(status & (status_non_finite | status_singular_inertia)) && step_size > settings_.divergence_bound)
        status |= status_diverged;
      if (status & (status_non_finite | status_singular_inertia | status_diverged)) break;
    }
    return status;
  }

  // A fault of the step: recorded at t with the state before it, which the run ends in.
  bool step_fault(unsigned step_status, double t, const State<Model>& before, double step_size) {
    if (!(step_status & (status_non_finite | status_singular_inertia | status_diverged))) return false;
    if (step_status & status_non_finite)
      record_fault<Model>(summary_, status_non_finite, t, before);
    else if (step_status & status_singular_inertia)
      record_fault<Model>(summary_, status_singular_inertia, t, before);
    else
      record_fault<Model>(summary_, status_diverged, t, before, step_size, settings_.divergence_bound);
    x_ = before;  // the final measures are those of the last good state
    return true;
  }

  void progress(long k, double t) {
    if constexpr (LogsProgress<Logger>) {
      if (!settings_.progress) return;
      const int percent = static_cast<int>(100.0 * k / std::max(1L, samples_));
      if (percent != last_percent_) log_.progress(Model::name, t, settings_.t_final, percent);
      last_percent_ = percent;
    }
  }

  // Finish: the final measures (of x, when the last row is not finite or a fault stopped the run),
  // the errors, the controller's stop, adaptation and switching, the traction and input summaries.
  SimulationSummary finish() {
    SimulationSummary& summary = summary_;
    Workspace<Model>& w = buffers_->w;
    summary.t_end = row_.t;
    if (!row_is_finite(row_) || summary.fault != status_ok) {
      evaluate_terms<Model>(plant_, x_.q, x_.v, w);
      row_.m = measure<Model>(plant_, G_, x_.q, x_.v, w);
    }
    summary.phi_s_final = row_.m.phi_s;
    summary.kappa_s_final = row_.m.kappa_s;
    summary.error_s_final = potential_error<Model>(P_, G_, x_.q, buffers_->distance);
    const ControllerState<Model>& cs = buffers_->loop.state();
    const bool pbvc = pbvc_supervised(settings_.controller);
    const Vec<Model::n>& target = pbvc ? cs.target_pbvc : cs.target_pbsc;
    double er2 = 0;
    for (int i = 0; i < Model::nr; ++i) {
      if (!shape_regulated<Model>(i)) continue;  // a free coordinate has no target to miss
      const double e = shape_error<Model>(x_.q, i, target(Model::ns + i));
      er2 += e * e;
      summary.error_r_max = std::max(summary.error_r_max, std::abs(e));
    }
    summary.error_r_final = std::sqrt(er2);
    summary.error_final = std::sqrt(summary.error_s_final * summary.error_s_final + er2);
    summary.t_stop = pbvc ? cs.pbvc.t_stop : cs.pbsc.t_stop;
    summary.stop_phi = pbvc ? G_.pbvc_stop.phi : G_.pbsc_stop.phi;
    for (int k = 0; k < Model::uncertain_count; ++k) summary.theta_hat_final.push_back(cs.adaptation.theta_hat(k));
    summary.switches = cs.pbsc.switches;
    if (!pbvc && !cs.pbsc.stopped) {
      summary.pbsc_unfinished = true;
      summary.pbsc_final =
          pbsc_conditions<Model>(cs.pbsc, P_, G_, summary.t_end, x_.q, x_.v, row_.m, buffers_->distance);
    }
    summary.switch_blocked = cs.pbsc.blocked;
    summary.switch_fallbacks = cs.pbsc.fallbacks;
    summary.switch_refused_candidates = cs.pbsc.refused_candidates;
    summary.converged = summary.t_stop >= 0 && summary.status == status_ok;
    buffers_->traction.finish(summary.traction);
    summary.traction_limit.margin = buffers_->loop.config().traction_margin;
    summary.traction_limit.finish();
    for (auto& in : summary.inputs)
      in.limited_fraction = static_cast<double>(in.limited_samples) / std::max(1, summary.samples);
    return summary;
  }

  const typename Model::Params& P_;
  const typename Model::Gains& G_;
  State<Model> x_;
  const SimulationSettings& settings_;
  const Logger& log_;
  SimulationSummary summary_;
  const std::unique_ptr<SimulationBuffers<Model>> buffers_;
  typename Model::Params plant_;  // not const: Model::parameter() reads it by a mutable reference
  const bool plant_differs_;
  const RealismSettings plant_effects_;
  Sensor<Model> sensor_;
  const double period_;
  const int substeps_;
  const double h_;
  const long samples_;
  ActuatorBank<Model::ni> actuators_;
  std::array<bool, Model::ni> limited_{};
  SampleRow<Model> row_;
  int last_percent_ = -1;
};

// `log` is any logger with header() and row(const SampleRow<Model>&), both const: the CSV writer by
// default, or the Python binding's recorder into NumPy arrays (python_binding.hpp); with
// settings.progress, a logger that has progress() (LogsProgress) is told the run's progress.
template <class Model, class Logger = CsvLogger<Model>>
SimulationSummary simulate(const typename Model::Params& P, const typename Model::Gains& G, State<Model> x,
                           const SimulationSettings& settings, const Logger& log) {
  // The front ends refuse such settings first; a direct caller gets the same words, never a
  // sample count that overflowed.
  if (const std::string problem = run_length_problem(settings.t_final, settings.dt, settings.control_period);
      !problem.empty())
    throw std::invalid_argument("simulate: " + problem);
  return SimulationRun<Model, Logger>(P, G, x, settings, log).run();
}

}  // namespace pcdgen
