// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The generated controller against a MuJoCo plant (docs/physics.md), the way a robot integrator
// runs it: at the control rate the ControlLoop gets q, q̇ read from MuJoCo's joints and its
// commands (clipped to the spec's actuator ranges at the measured speed) go to MuJoCo's actuators,
// held while MuJoCo steps at its own timestep. The log and the summary are the built-in plant's
// (simulation.hpp), plus what only a physical plant has: the contact points' slip, the friction
// used against the cone, and the constraint residual ‖As ṡ‖ of the measured state.
#include "pcdgen/mujoco_plant.hpp"  // first: MuJoCo, then runtime.hpp, which configures Eigen

#include <cmath>
#include <memory>
#include <string>

#include "pcdgen/controller.hpp"
#include "pcdgen/csv_logger.hpp"
#include "pcdgen/simulation.hpp"
#include "pcdgen/supervisors.hpp"

namespace pcdgen {

struct MujocoSummary {
  SimulationSummary run;
  double slip_peak = 0;        // [m/s] the fastest contact point over the samples
  int slip_samples = 0;        // samples whose fastest contact point exceeds the threshold
  double slip_fraction = 0;    // of the logged samples
  double traction_peak = 0;    // the largest |f_t| / (μ f_n): 1 is the friction cone's boundary
  int traction_samples = 0;    // samples at the cone (|f_t| ≥ 0.99 μ f_n)
  int no_contact_samples = 0;  // samples with no slip geom touching anything with friction
  int substeps = 0;            // MuJoCo steps per control sample
  double settle_time = 0;
  bool unstable = false;  // MuJoCo met a bad acceleration and reset its state: the run stopped there
  std::string error;      // a setting MuJoCo's model cannot run (timestep against the control period)
};

// Runs the closed loop from the spec's (q0, q̇0) for settings.t_final seconds.
template <class Model, class Logger = CsvLogger<Model>>
MujocoSummary mujoco_simulate(const typename Model::Params& P, const typename Model::Gains& G, const Vec<Model::n>& q0,
                              const Vec<Model::n>& dq0, const SimulationSettings& settings, MujocoPlant<Model>& plant,
                              const Logger& log, double settle_time = 0.5) {
  MujocoSummary out;
  SimulationSummary& summary = out.run;
  const double period = settings.control_period > 0 ? settings.control_period : settings.dt;
  const double h = plant.timestep();
  out.substeps = static_cast<int>(std::lround(period / h));
  if (out.substeps < 1 || std::abs(out.substeps * h - period) > 1e-9 * period) {
    out.error = "the control period " + std::to_string(period) + " s is not a whole multiple of MuJoCo's timestep " +
                std::to_string(h) + " s (the MJCF's <option timestep>)";
    return out;
  }
  out.settle_time = settle_time;
  plant.settle(q0, dq0, settle_time);

  struct Buffers {
    ControlLoop<Model> loop;
    DistanceScratch<Model> distance;
    typename Model::ConstraintMatrix A_s;
  };
  const auto buffers = std::make_unique<Buffers>();
  ControlLoop<Model>& loop = buffers->loop;
  typename ControlLoop<Model>::Config c = simulated_controller<Model>(P, G, settings, period);
  c.limit_commands = settings.actuators;  // the spec's torque ranges, as a driver would enforce them
  loop.configure(c);

  Vec<Model::n> q, dq;
  plant.read(q, dq);
  loop.activate(0.0, q, dq);
  const long samples = static_cast<long>(std::floor(settings.t_final / period + 1e-9));
  summary.inputs.assign(Model::ni, InputSummary{});
  log.header();
  SampleRow<Model> row{};
  row.q = q, row.dq = dq;  // the final measures' state if the first read is already a fault
  row.v.setZero();
  Vec<Model::ni> u;
  const std::array<Actuator, Model::ni> actuators = model_actuators<Model>();
  for (long k = 0; k <= samples; ++k) {
    const double t = k * period;
    plant.read(q, dq);
    if (!q.allFinite() || !dq.allFinite()) {
      summary.fault = status_non_finite;
      summary.fault_time = t;
      summary.status |= status_non_finite;
      break;
    }
    const double size = std::max(q.template lpNorm<Eigen::Infinity>(), dq.template lpNorm<Eigen::Infinity>());
    if (size > settings.divergence_bound) {
      summary.fault = status_diverged;
      summary.fault_time = t, summary.fault_value = size, summary.fault_limit = settings.divergence_bound;
      summary.status |= status_diverged;
      break;
    }
    const unsigned control = loop.update(t, q, dq, u);
    summary.status |= loop.step_status() & ~status_constraint_drift;
    row = loop.sample();
    row.t = t;
    row.q = q;
    row.dq = dq;
    row.v = loop.velocity();
    row.u_cmd = loop.output().u;
    row.c.u = u;
    const Workspace<Model>& w = loop.workspace();
    pattern_transpose_times(w.B, dq, row.omega);
    pattern_times(w.B, u, row.tau);
    row.tau += w.tau0;
    Model::constraint(P, q, buffers->A_s);
    double scale = 1;
    summary.max_constraint_residual =
        std::max(summary.max_constraint_residual, constraint_residual<Model>(buffers->A_s, dq, scale));
    const ContactState contact = plant.contacts();
    out.slip_peak = std::max(out.slip_peak, contact.slip);
    out.slip_samples += contact.slip > plant.spec().slip_threshold ? 1 : 0;
    out.traction_peak = std::max(out.traction_peak, contact.traction);
    out.traction_samples += contact.traction >= 0.99 ? 1 : 0;
    out.no_contact_samples += contact.contacts == 0 ? 1 : 0;
    if (row_is_finite(row)) {
      log.row(row);
      ++summary.samples;
      for (int i = 0; i < Model::ni; ++i) {
        InputSummary& in = summary.inputs[i];
        in.peak_u_cmd = std::max(in.peak_u_cmd, std::abs(row.u_cmd(i)));
        in.peak_u = std::max(in.peak_u, std::abs(u(i)));
        in.peak_speed = std::max(in.peak_speed, motor_speed(actuators[i], row.omega(i)));
        in.limited_samples += (control & control_limited) && loop.limited(i) ? 1 : 0;
      }
    }
    if (k == samples) break;
    plant.command(u);
    for (int j = 0; j < out.substeps; ++j) plant.step();
    if (plant.unstable()) {  // MuJoCo has reset its state: nothing after this is the robot's motion
      summary.fault = status_non_finite;
      summary.fault_time = t;
      summary.status |= status_non_finite;
      out.unstable = true;
      break;
    }
  }
  summary.t_end = row.t;
  if (summary.status != status_ok) summary.status_time = summary.status_time < 0 ? row.t : summary.status_time;
  // The final measures at the last state read, against the nominal model the controller uses.
  summary.phi_s_final = row.m.phi_s;
  summary.kappa_s_final = row.m.kappa_s;
  summary.error_s_final = potential_error<Model>(P, G, row.q, buffers->distance);
  const ControllerState<Model>& cs = loop.state();
  const Vec<Model::n>& target = pbvc_supervised(settings.controller) ? cs.target_pbvc : cs.target_pbsc;
  double er2 = 0;
  for (int i = 0; i < Model::nr; ++i) {
    if (!shape_regulated<Model>(i)) continue;
    const double e = shape_error<Model>(row.q, i, target(Model::ns + i));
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
    summary.pbsc_final = pbsc_conditions<Model>(cs.pbsc, P, G, summary.t_end, row.q, row.v, row.m, buffers->distance);
  }
  summary.switch_blocked = cs.pbsc.blocked;
  summary.switch_fallbacks = cs.pbsc.fallbacks;
  summary.switch_refused_candidates = cs.pbsc.refused_candidates;
  summary.converged = summary.t_stop >= 0 && summary.status == status_ok;
  for (auto& in : summary.inputs)
    in.limited_fraction = static_cast<double>(in.limited_samples) / std::max(1, summary.samples);
  out.slip_fraction = static_cast<double>(out.slip_samples) / std::max(1, summary.samples);
  return out;
}

}  // namespace pcdgen
