#pragma once
// Closed-loop simulation: sampled control with zero-order hold, RK4 between samples, PBVC or
// PBSC supervision, a CSV row per sample, and a summary of how the run ended.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <algorithm>
#include <cstdio>

#include "pcdgen/control.hpp"
#include "pcdgen/csv_logger.hpp"
#include "pcdgen/integrator.hpp"
#include "pcdgen/realism.hpp"
#include "pcdgen/supervisors.hpp"

namespace pcdgen {

enum class Controller { pbvc, pbsc };

struct SimulationSettings {
  Controller controller = Controller::pbvc;
  double t_final = 20;
  double dt = 1e-3;           // integration step
  double control_period = 0;  // 0: control at every integration step
  PbscSettings pbsc;
  RealismSettings realism;  // Sec. V-D effects; off by default
  bool progress = false;    // print progress to stderr
};

struct SimulationSummary {
  bool converged = false;  // the stopping criterion fired and no status flag was raised
  double t_stop = -1;
  double t_end = 0;
  double phi_s_final = 0, kappa_s_final = 0, error_final = 0, error_s_final = 0, error_r_final = 0;
  double max_constraint_residual = 0;  // max ‖As ṡ‖ over the samples
  unsigned status = status_ok;
  double status_time = -1;  // first time a status flag was raised
  EventLog switches;        // PBSC switching instants with ϕs there and the conditions of Th. 3
  long switch_blocked = 0;  // samples where 1)-3) held but no manifold satisfied (28)
  int samples = 0;
};

template <class Model>
struct SampleRow {
  double t = 0;
  Vec<Model::n> q, dq, tau;
  Vec<Model::nv> v;
  Measures m;
  int sigma;
  ControlOutput<Model> c;
};

// One control sample: supervisor, control laws (19) and (24)/(25), allocation. Allocation-free.
template <class Model>
struct ControllerState {
  PbvcSupervisor<Model> pbvc;
  PbscSupervisor<Model> pbsc;
  Vec<Model::n> target_pbvc, target_pbsc;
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
  Mat<Model::ns, Model::ns> hess;
  Model::phi_s_derivatives(P, G, x.q, grad, hess);
  control_us<Model>(G, x.v, w, grad, row.c.us);
  if (which == Controller::pbvc) {
    Vec<Model::nr> ro, dro, ddro;
    cs.pbvc.reference(P, G, t, x.q, row.m, cs.target_pbvc.template tail<Model::nr>(), ro, dro, ddro);
    control_ur_pbvc<Model>(G, x.q, x.v, w, ro, dro, ddro, row.c.ur);
    row.sigma = cs.pbvc.sigma();
  } else {
    cs.pbsc.update(P, G, t, x.q, x.v, row.m, cs.target_pbsc.template tail<Model::nr>());
    control_ur_pbsc<Model>(G, x.q, x.v, w, cs.pbsc.r_ref, row.c.ur);
    row.sigma = cs.pbsc.sigma + 1;
  }
  const unsigned status = allocate<Model>(P, x.q, w, row.c);
  pattern_times<Model::B_pattern>(w.B, row.c.u, row.tau);
  row.tau += w.tau0;
  return status;
}

// v = [νs; ṙ] from a velocity estimate q̇: the least-squares solution of S(q) v = q̇ (normal
// equations with a fixed-size LDLT: allocation-free).
template <class Model>
Vec<Model::nv> shape_velocity(const typename Model::Params& P, const Vec<Model::n>& q,
                              const Vec<Model::n>& qdot) noexcept {
  typename Model::Kinematics k;
  Model::kinematics(P, q, k);
  const Mat<Model::nv, Model::nv> StS = k.S.transpose() * k.S;
  return StS.ldlt().solve(k.S.transpose() * qdot);
}

template <class Model>
SimulationSummary simulate(const typename Model::Params& P, const typename Model::Gains& G, State<Model> x,
                           const SimulationSettings& settings, const CsvLogger<Model>& log) {
  SimulationSummary summary;
  Workspace<Model> w, plant_w;
  const RealismSettings& real = settings.realism;
  // The plant may differ from the nominal model the controller uses.
  const typename Model::Params plant =
      real.enabled ? perturbed_parameters<Model>(P, real.parameter_spread, real.seed) : P;
  Sensor<Model> sensor(real);
  ControllerState<Model> cs;
  cs.pbsc.settings = settings.pbsc;
  Model::targets(P, G, cs.target_pbvc, cs.target_pbsc);
  cs.pbsc.start(P, G, x.q);
  const double period = settings.control_period > 0 ? settings.control_period : settings.dt;
  const int substeps = std::max(1, static_cast<int>(std::lround(period / settings.dt)));
  const double h = period / substeps;
  const long samples = static_cast<long>(std::floor(settings.t_final / period + 1e-9));
  log.header();
  SampleRow<Model> row;
  Mat<Model::p, Model::ns> A_s;
  int last_percent = -1;
  for (long k = 0; k <= samples; ++k) {
    const double t = k * period;
    unsigned status = status_ok;
    if (real.enabled) {
      // The controller sees measured poses and differentiated velocities; the log shows the truth.
      State<Model> seen;
      seen.q = sensor.measure(x.q);
      seen.v = shape_velocity<Model>(P, seen.q, sensor.differentiate(seen.q, period));
      status |= control_step<Model>(P, G, settings.controller, t, seen, w, cs, row);
      for (int i = 0; i < Model::ni; ++i) row.c.u(i) = std::clamp(row.c.u(i), -real.u_max, real.u_max);
      evaluate_terms<Model>(plant, x.q, x.v, plant_w);
      row.q = x.q;
      row.v = x.v;
      row.dq = plant_w.dq;
      row.m = measure<Model>(plant, G, x.q, x.v, plant_w);
      row.tau.noalias() = w.B * row.c.u;
      row.tau += w.tau0;
    } else {
      status |= control_step<Model>(P, G, settings.controller, t, x, w, cs, row);
    }
    log.row(row);
    ++summary.samples;
    Model::constraint(plant, x.q, A_s);
    const double residual = (A_s * row.dq.template head<Model::ns>()).norm();
    summary.max_constraint_residual = std::max(summary.max_constraint_residual, residual);
    if (k < samples)
      for (int j = 0; j < substeps; ++j)
        status |= real.enabled ? plant_rk4_step<Model>(plant, real, x.q, x.v, row.c.u, h, plant_w)
                               : rk4_step<Model>(P, x, row.c.u, h, w, /*evaluated=*/j == 0);
    if (status != status_ok && summary.status == status_ok) summary.status_time = t;
    summary.status |= status;
    if (status & (status_non_finite | status_singular_inertia)) break;
    if (settings.progress) {
      const int percent = static_cast<int>(100.0 * k / std::max(1L, samples));
      if (percent != last_percent)
        std::fprintf(stderr, "\r  %s: t = %.2f / %.2f s (%d%%)", Model::name, t, settings.t_final, percent);
      last_percent = percent;
    }
  }
  if (settings.progress) std::fputc('\n', stderr);
  summary.t_end = row.t;
  summary.phi_s_final = row.m.phi_s;
  summary.kappa_s_final = row.m.kappa_s;
  summary.error_s_final = potential_error<Model>(P, G, x.q);
  const Vec<Model::n>& target = settings.controller == Controller::pbvc ? cs.target_pbvc : cs.target_pbsc;
  double er2 = 0;
  for (int i = 0; i < Model::nr; ++i) {
    const double r = x.q(Model::ns + i), rd = target(Model::ns + i);
    const double e = Model::r_is_angle[i] ? wrapped_difference(r, rd) : r - rd;
    er2 += e * e;
  }
  summary.error_r_final = std::sqrt(er2);
  summary.error_final = std::sqrt(summary.error_s_final * summary.error_s_final + er2);
  summary.t_stop = settings.controller == Controller::pbvc ? cs.pbvc.t_stop : cs.pbsc.t_stop;
  summary.switches = cs.pbsc.switches;
  summary.switch_blocked = cs.pbsc.blocked;
  summary.converged = summary.t_stop >= 0 && summary.status == status_ok;
  return summary;
}

}  // namespace pcdgen
