// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The generated controller in a robot's own control loop (docs/deploy.md): measured q and q̇ in,
// the inputs u out, at the loop's period. Its lifecycle is that of a ros2_control controller:
//
//   pcdgen::ControlLoop<Model> loop;       // the spec's parameters and gains, PBVC
//   loop.configure(config);                // on_configure: controller, gains, period, limits
//   loop.activate(t, q, qdot);             // on_activate: PBSC takes its first σ, the clock starts
//   loop.update(t, q, qdot, u);            // update: every period, from the measurements
//   loop.deactivate();                     // on_deactivate: the command is zero from then on
//
// Everything here is noexcept, allocation-free and without I/O or exceptions; it needs only
// Eigen and the generated header, and compiles with -fno-exceptions -fno-rtti. The object holds
// every scratch matrix by value: for a large formation give it static storage or the heap, not a
// small thread's stack.
//
// Units: t in seconds (any origin: the controller's own clock starts at activate), q in the
// spec's coordinates and units, q̇ their time derivatives, u in each input's own units (N m or N at
// the joint), in the order of Model::input_names.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "pcdgen/actuators.hpp"
#include "pcdgen/control_step.hpp"
#include "pcdgen/traction_limit.hpp"
#include "pcdgen/velocity_estimator.hpp"

namespace pcdgen {

// What activate() and update() report, as bits (0: the command is the controller's, as computed).
// After any of control_refused the command is the safe one: zero at every input.
enum ControlStatus : unsigned {
  control_ok = 0u,
  control_limited = 1u << 0,           // a command was limited to its actuator's range (limited(i))
  control_residual = 1u << 1,          // the measurement's ‖As ṡ‖ exceeds Config::residual_limit (slip, encoder)
  control_not_active = 1u << 2,        // update() before activate() or after deactivate()
  control_non_finite_input = 1u << 3,  // t, q or q̇ is NaN or infinite
  control_out_of_bounds = 1u << 4,     // a shape coordinate outside [r_lower, r_upper]
  control_time_backwards = 1u << 5,    // t is not after the previous update's
  control_time_jump = 1u << 6,         // t is more than max_gap periods after the previous update's
  control_singular = 1u << 7,          // singular inertia or allocation at q: no command realises (us, ur)
  control_non_finite_command = 1u << 8,  // the command came out NaN or infinite
  // Config::traction_margin > 0 (traction_limit.hpp): the command was scaled by traction_scale() < 1
  // so that every contact needs at most margin·μN; and where no scale in [0, 1] achieves that (the
  // state itself needs more, e.g. a turn's centripetal force), the scale of the least excess.
  control_traction_scaled = 1u << 9,
  control_traction_infeasible = 1u << 10,
};
inline constexpr unsigned control_refused = control_not_active | control_non_finite_input | control_out_of_bounds |
                                            control_time_backwards | control_time_jump | control_singular |
                                            control_non_finite_command;

// The first reason a status gives, for logs.
inline const char* control_status_text(unsigned s) noexcept {
  if (s == control_ok) return "ok";
  if (s & control_not_active) return "not active";
  if (s & control_non_finite_input) return "non-finite measurement";
  if (s & control_out_of_bounds) return "shape coordinate out of bounds";
  if (s & control_time_backwards) return "time went backwards";
  if (s & control_time_jump) return "time jumped past max_gap periods";
  if (s & control_singular) return "singular inertia or allocation";
  if (s & control_non_finite_command) return "non-finite command";
  if (s & control_residual) return "constraint residual above its limit";
  if (s & control_traction_infeasible) return "beyond traction at any scale of the command";
  if (s & control_limited) return "command limited";
  return "command scaled to traction";
}

template <class Model>
class ControlLoop {
 public:
  static constexpr int n = Model::n, nr = Model::nr, ni = Model::ni;
  using Params = typename Model::Params;
  using Gains = typename Model::Gains;

  struct Config {
    Controller controller = Controller::pbvc;
    Params parameters{};  // the spec's values
    // The controller's gains: the spec's, with its per-controller overrides (control.pbvc.gains,
    // control.pbsc.gains) for `controller`, unless custom_gains.
    bool custom_gains = false;
    Gains gains{};
    SwitchingThresholds thresholds = Gains{}.pbsc_thresholds;  // Theorem 3's, as generated
    RobustnessSettings robustness{};                           // Sec. IV-D's controllers
    double period = 1e-3;  // [s] the loop's period; the adaptive PBVC integrates θ̂ over it
    double max_gap = 5;    // an update later than max_gap periods after the previous one is refused
    std::array<Actuator, Model::ni> actuators = model_actuators<Model>();
    bool limit_commands = true;  // clip u to each actuator's torque range at the measured speed
    // > 0 (models with a traction block only): after the clip, a u beyond traction_margin·μN at a
    // contact at the measured state is scaled to it (traction_limit.hpp), the r-loop's share
    // first (scale_r_loop_first), else the whole u. 0: off, the command as computed. By default
    // the spec's traction.command_margin.
    double traction_margin = model_traction_margin<Model>();
    // The shapes it accepts: the spec's bounds by default (±infinity where it gives none; an
    // angle's modulo 2π, so [−π, π] accepts every heading).
    Vec<Model::nr> r_lower = model_bound(true), r_upper = model_bound(false);
    double residual_limit = std::numeric_limits<double>::infinity();  // ‖As ṡ‖ / max(1, ‖As‖‖ṡ‖)
    double velocity_filter_hz = 0;  // the pose-only update's low-pass on differentiated poses (0: none)
  };

  ControlLoop() noexcept { configure(Config{}); }

  // Takes the configuration; the loop is then inactive until activate().
  void configure(const Config& c) noexcept {
    config_ = c;
    G_ = c.gains;
    if (!c.custom_gains) Model::controller_gains(G_, gain_set(c.controller));
    active_ = false;
  }

  // Starts the controller at the measured state: its clock at t, PBSC's first σ (the nearest
  // switching configuration's 2π-equivalent of the first), the adaptive PBVC's θ̂ at the
  // parameters. Refuses (and stays inactive) on a non-finite or out-of-bounds measurement.
  unsigned activate(double t, const Vec<Model::n>& q, const Vec<Model::n>& qdot) noexcept {
    active_ = false;
    if (const unsigned bad = measurement_problem(t, q, qdot)) return bad;
    // A fresh state in place (a copy of a temporary would copy its unset vectors).
    std::destroy_at(&cs_);
    std::construct_at(&cs_);
    cs_.pbsc.settings = config_.thresholds;
    cs_.robustness = config_.robustness;
    cs_.period = config_.period;
    Model::targets(config_.parameters, G_, cs_.target_pbvc, cs_.target_pbsc);
    cs_.pbsc.start(config_.parameters, G_, q);
    estimator_.reset();
    estimator_.update(q, config_.period, config_.velocity_filter_hz);
    t0_ = t;
    last_t_ = t;
    updated_ = false;
    limited_ = {};
    traction_ = {};
    active_ = true;
    return control_ok;
  }

  // The command u for the measured (q, q̇) at time t. On a refused status u is zero.
  unsigned update(double t, const Vec<Model::n>& q, const Vec<Model::n>& qdot, Vec<Model::ni>& u) noexcept {
    limited_ = {};
    traction_ = {};
    unsigned status = admit(t, q, qdot);
    step_status_ = status & control_non_finite_input ? status_non_finite : status_ok;
    if (status & control_refused) return u.setZero(), status;
    last_t_ = t;
    updated_ = true;
    const Params& P = config_.parameters;
    // v = [νs; ṙ] in the least-squares sense of q̇ = S(q) v, and how far q̇ is from D(q).
    x_.q = q;
    x_.v = shape_velocity<Model>(P, q, qdot, kinematics_);
    qdot_ = qdot;
    // The residual is evaluated here only to be judged against a limit, else when asked for.
    if (config_.residual_limit < unlimited && constraint_residual() > config_.residual_limit)
      status |= control_residual;
    const unsigned step = step_status_ = control_step<Model>(P, G_, config_.controller, t - t0_, x_, w_, cs_, row_);
    // The laws need no inverse of Hs or Hr, but at a singular inertia the robot's motion is not
    // the one they were derived for (near a degenerate configuration of M): no command.
    if ((step & (status_singular_inertia | status_singular_allocation)) || !inertia_regular())
      return u.setZero(), status | control_singular;
    if ((step & status_non_finite) || !row_.c.u.allFinite()) return u.setZero(), status | control_non_finite_command;
    u = row_.c.u;
    Vec<Model::ni> omega;
    if (config_.limit_commands) {
      pattern_transpose_times(w_.B, qdot, omega);  // each input's measured joint velocity Bᵀq̇
      status |= clip(omega, u);
    }
    if constexpr (HasTraction<Model>) {
      if (config_.traction_margin > 0) {
        // w_ still holds the terms at the measured state, where control_step() evaluated them.
        traction_ = pcdgen::traction_scale<Model>(P, x_.q, x_.v, u, config_.traction_margin, w_);
        if (traction_.scale < 1) {
          if (!scale_r_loop_first(P, omega, u)) u *= traction_.scale;
          status |= control_traction_scaled;
          // c·u and u_s + c (u − u_s) stay within the torque ranges (which hold u and u_s, and 0
          // below a motor's no-load speed); above it a range may exclude 0, and the actuator's
          // limit comes first.
          if (config_.limit_commands) status |= clip(omega, u);
        }
        if (traction_.infeasible) status |= control_traction_infeasible;
      }
    }
    return status;
  }

  // For robots that measure only poses: q̇ from successive poses through VelocityEstimator (the
  // emulated experiment's filter, Config::velocity_filter_hz), then update(t, q, q̇, u). The
  // first update after activate() differentiates against the pose given there.
  unsigned update(double t, const Vec<Model::n>& q, Vec<Model::ni>& u) noexcept {
    // A refused measurement must not reach the filter either.
    if (const unsigned refused = admit(t, q, Vec<Model::n>::Zero()) & control_refused) return u.setZero(), refused;
    const double dt = t - last_t_;  // 0 only for a first update at the activation's time
    const Vec<Model::n> qdot = dt > 0 ? estimator_.update(q, dt, config_.velocity_filter_hz) : estimator_.velocity;
    return update(t, q, qdot, u);
  }

  void deactivate() noexcept { active_ = false; }

  bool active() const noexcept { return active_; }
  const Config& config() const noexcept { return config_; }
  const Gains& gains() const noexcept { return G_; }
  // The last update's supervisor and measures: PBVC's phase (1 following the profile, 0 holding
  // r once the stop rule fired), PBSC's σ (1 … switching_count; 0 after the final switch to r_d).
  int sigma() const noexcept { return row_.sigma; }
  double phi_s() const noexcept { return row_.m.phi_s; }
  double kappa_s() const noexcept { return row_.m.kappa_s; }
  const Measures& measures() const noexcept { return row_.m; }
  bool stopped() const noexcept { return pbvc_supervised(config_.controller) ? cs_.pbvc.stopped : cs_.pbsc.stopped; }
  // When the stop rule fired, in the controller's clock (seconds since activate); −1 before.
  double t_stop() const noexcept { return pbvc_supervised(config_.controller) ? cs_.pbvc.t_stop : cs_.pbsc.t_stop; }
  // The last measurement's ‖As ṡ‖ / max(1, ‖As‖‖ṡ‖): ~1e-16 for a velocity in D(q); 0 before the
  // first update.
  double constraint_residual() const noexcept {
    if (!updated_) return 0;
    typename Model::ConstraintMatrix A_s;
    Model::constraint(config_.parameters, x_.q, A_s);
    double scale = 1;
    const double residual = pcdgen::constraint_residual<Model>(A_s, qdot_, scale);
    return residual / scale;
  }
  bool limited(int input) const noexcept { return limited_[input]; }
  // The last update's traction scale c, of the clipped command's r-loop share or of the whole
  // command (traction_r_loop_only()); 1 when the option is off, the model has no traction block,
  // or the command was within traction. And the largest |F|/(μN) of the command it gave (0 when
  // not evaluated).
  double traction_scale() const noexcept { return traction_.scale; }
  double traction_ratio() const noexcept { return traction_.ratio; }
  // Whether that c scaled only the r-loop's share, the s-loop's command kept whole
  // (u = u_s + c (u − u_s)); false: the whole command (c·u), or not scaled.
  bool traction_r_loop_only() const noexcept { return traction_.r_loop_only; }
  // The last update's v = [νs; ṙ], us and ur of eqs. (19) and (24)/(25), and the unclipped u.
  const Vec<Model::nv>& velocity() const noexcept { return x_.v; }
  const ControlOutput<Model>& output() const noexcept { return row_.c; }
  // The PBSC's switches so far (times, ϕs, σ and Theorem 3's conditions at each).
  const EventLog& switches() const noexcept { return cs_.pbsc.switches; }
  // The PBSC's obstacle rule (a Model with control.obstacles): the manifolds of W(s, σ) it passed
  // over because their path was not clear, and the switches at which it found none clear and took
  // the farthest of W all the same.
  long refused_candidates() const noexcept { return cs_.pbsc.refused_candidates; }
  long fallback_switches() const noexcept { return cs_.pbsc.fallbacks; }
  // What the simulator logs and summarises of the last update: the sample (measures, σ, us, ur,
  // u, θ̂, the sliding term), the supervisors' and the adaptation's state, the terms evaluated at
  // the measured state (B, τ0 among them), and control_step's own status bits (status_ok,
  // status_singular_allocation, …; status_non_finite for a refused non-finite measurement).
  const SampleRow<Model>& sample() const noexcept { return row_; }
  const ControllerState<Model>& state() const noexcept { return cs_; }
  const Workspace<Model>& workspace() const noexcept { return w_; }
  unsigned step_status() const noexcept { return step_status_; }

 private:
  unsigned measurement_problem(double t, const Vec<Model::n>& q, const Vec<Model::n>& qdot) const noexcept {
    if (!std::isfinite(t) || !q.allFinite() || !qdot.allFinite()) return control_non_finite_input;
    for (int i = 0; i < Model::nr; ++i) {
      const double lower = config_.r_lower(i), upper = config_.r_upper(i);
      double r = q(Model::ns + i);
      if (Model::r_is_angle[i] && std::isfinite(lower)) {
        // An angle is the same shape at every 2π: a range of 2π or more holds every heading;
        // otherwise its representative in [lower, lower + 2π) is judged.
        if (upper - lower >= two_pi && std::isfinite(r)) continue;
        r = lower + std::fmod(std::fmod(r - lower, two_pi) + two_pi, two_pi);
      }
      if (!(r >= lower && r <= upper)) return control_out_of_bounds;
    }
    return control_ok;
  }

  // The generated header's bounds of r (headers before they were emitted: none).
  static Vec<Model::nr> model_bound(bool lower) noexcept {
    Vec<Model::nr> out = Vec<Model::nr>::Constant(lower ? -unlimited : unlimited);
    if constexpr (requires { Model::r_lower; })
      for (int i = 0; i < Model::nr; ++i) out(i) = lower ? Model::r_lower[i] : Model::r_upper[i];
    return out;
  }

  unsigned admit(double t, const Vec<Model::n>& q, const Vec<Model::n>& qdot) const noexcept {
    if (!active_) return control_not_active;
    if (const unsigned bad = measurement_problem(t, q, qdot)) return bad;
    // The first update may come at the activation's time; later ones must move on.
    if (updated_ ? !(t > last_t_) : !(t >= last_t_)) return control_time_backwards;
    if (t - last_t_ > config_.max_gap * config_.period) return control_time_jump;
    return control_ok;
  }

  // The traction limit's preferred scaling: the s-loop's command (eq. 19 with ur = 0, allocated
  // and clipped) kept whole and only the r-loop's share u − u_s scaled, u = u_s + c (u − u_s).
  // Scaling the whole command also scales us's decoupling Qsr ṙ, and the uncompensated (1 − c)
  // Qsr ṙ then does work on νs: after PBVC's stop, while r turns to r_d, that work lifted ϕs
  // 70-fold out of the stop set (docs/physics.md). With us whole, d(κs + ϕs)/dt = −‖νs‖²_bs
  // (eq. 21) whatever r does. False (u untouched) where u_s alone exceeds traction at some
  // contact or its allocation fails: the caller then scales the whole command.
  bool scale_r_loop_first(const Params& P, const Vec<Model::ni>& omega, Vec<Model::ni>& u) noexcept {
    s_loop_ = row_.c;
    s_loop_.ur.setZero();
    if (allocate<Model>(P, x_.q, w_, s_loop_) != status_ok || !s_loop_.u.allFinite()) return false;
    Vec<Model::ni>& us_part = s_loop_.u;
    if (config_.limit_commands)  // within the actuators, so that every u_s + c (u − u_s) is
      for (int i = 0; i < Model::ni; ++i) {
        const TorqueRange range = torque_range(config_.actuators[i], omega(i));
        us_part(i) = std::clamp(us_part(i), range.lo, range.hi);
      }
    const Vec<Model::ni> r_part = u - us_part;
    const TractionScale r_scale =
        pcdgen::traction_scale<Model>(P, x_.q, x_.v, us_part, r_part, config_.traction_margin, w_);
    if (r_scale.infeasible) return false;
    traction_ = r_scale;
    traction_.r_loop_only = true;
    u = us_part + r_scale.scale * r_part;
    return true;
  }

  // Clips u to each actuator's torque range at the joint velocities omega; control_limited if any.
  unsigned clip(const Vec<Model::ni>& omega, Vec<Model::ni>& u) noexcept {
    unsigned status = control_ok;
    for (int i = 0; i < Model::ni; ++i) {
      const TorqueRange range = torque_range(config_.actuators[i], omega(i));
      const double clipped = std::clamp(u(i), range.lo, range.hi);
      if (clipped != u(i)) limited_[i] = true, status = control_limited;
      u(i) = clipped;
    }
    return status;
  }

  // Hs and Hr of the last evaluation pass the dynamics' own singularity test (dynamics.hpp).
  bool inertia_regular() const noexcept {
    Vec<Model::nu> xs;
    Vec<Model::nr> xr;
    return solve_spd<Model::nu, Model::Hs_diagonal>(w_.terms.Hs, Vec<Model::nu>::Zero(), xs) == status_ok &&
           solve_spd<Model::nr, Model::Hr_diagonal>(w_.terms.Hr, Vec<Model::nr>::Zero(), xr) == status_ok;
  }

  Config config_;
  Gains G_;
  ControllerState<Model> cs_;
  Workspace<Model> w_;
  SampleRow<Model> row_{};
  State<Model> x_;
  typename Model::Kinematics kinematics_;
  Vec<Model::n> qdot_;
  VelocityEstimator<Model> estimator_;
  std::array<bool, Model::ni> limited_{};
  TractionScale traction_;
  ControlOutput<Model> s_loop_;  // scale_r_loop_first()'s allocation of us alone
  double t0_ = 0, last_t_ = 0;
  unsigned step_status_ = status_ok;
  bool active_ = false, updated_ = false;
};

}  // namespace pcdgen
