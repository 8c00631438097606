// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// Actuators between the controller and the plant (spec key actuation.actuators): per input a
// transport delay in control samples, a first-order lag, and a torque limit that for a geared DC
// motor depends on the joint velocity (the linear torque–speed curve). The commanded input u_cmd
// goes through them in that order; the plant gets the applied input. Allocation-free.
//
// Units: u in the input's own units (N m or N at the joint), ω the input's joint velocity, i.e.
// the entry of Bᵀq̇ (the power conjugate of u: uᵀBᵀq̇ = τᵀq̇), motor speed G·ω [rad/s].
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "pcdgen/settings.hpp"  // Actuator, unlimited, max_actuator_delay

namespace pcdgen {

struct TorqueRange {
  double lo = -unlimited, hi = unlimited;
};

// Whether the actuator is the DC-motor model: a current limit with the motor's line (τs, ω0, Is).
inline bool dc_motor(const Actuator& a) noexcept {
  return std::isfinite(a.current_limit) && std::isfinite(a.stall_current) && std::isfinite(a.stall_torque) &&
         std::isfinite(a.no_load_speed);
}

// The joint torques the actuator can apply at joint velocity ω, also clipped by `extra_limit`
// (the emulated experiment's u_max) and torque_limit.
//
// The envelope (no current_limit): in the direction of motion the motor's linear torque–speed
// curve gives G·τs·(1 − G|ω|/ω0), never below 0 (beyond the no-load speed the wheel coasts).
// Against the motion (braking) it is capped at G·τs. At ω = 0 both directions give G·τs, so the
// range is continuous in ω.
//
// The DC-motor model (current_limit given): the voltage V ∈ [−Vs, Vs] across the winding and the
// back-EMF ke·G·ω give i = (V − ke·G·ω)/R, so the motor torque kt·i lies in the strip
// τs·[−1 − G·ω/ω0, 1 − G·ω/ω0]: above the no-load speed even full voltage forward brakes (the
// back-EMF exceeds the supply and the current reverses), and back-driven the motor generates
// more than the stall torque, as far as the driver's current limit, |kt·i| ≤ τs·I_limit/Is. Far
// above the no-load speed both ends reach the limit: the motor brakes at it whatever is commanded.
// The torque limits then clip both ends the same way, so lo ≤ hi always.
//
// In the datasheet's terms (supply Vs, winding resistance R, torque constant kt, back-EMF constant
// ke) the line is τ = kt·(V − ke·G·ω)/R with V ∈ [−Vs, Vs]: τs = kt·Vs/R, Is = Vs/R, ω0 = Vs/ke, so
// (τs, ω0, Is) say the same as (Vs, kt, R) with ke = Vs/ω0. The command is a torque (a
// current-controlled driver); the range is what the supply rails and the current limit allow.
// The Pololu 37D 12 V motor of the WMR specs (Pololu, "37D Metal Gearmotors", datasheet rev. 1.2,
// motor without gearbox, item 4750): 10 000 rpm (ω0 = 1047 rad/s) and 0.2 A at no load, stall
// 5 kg mm (τs = 0.049 N m) and Is = 5.5 A at 12 V, hence R = 2.18 Ω, kt = 8.9e-3 N m/A,
// ke = 11.5e-3 V s/rad (kt < ke: the extrapolated stall torque includes the motor's friction).
// With the 18.75:1 gearbox the datasheet gives 530 rpm and 85 kg mm = 0.83 N m stall, 91 % of
// G·τs = 0.92 N m: the gearbox's loss, which gear_efficiency η states (default 1: none).
//
// The gearbox's efficiency η: the joint gets η·G times the motor torque while the motor turns at
// G·ω, so every torque of both models (the line and the current limit) is scaled by η at the joint
// and the speeds are not. One η in both directions of power flow: a back-driven gearbox is less
// efficient than that, which this model does not count.
inline TorqueRange torque_range(const Actuator& a, double omega, double extra_limit = unlimited) noexcept {
  const double peak = a.gear_efficiency * a.gear_ratio * a.stall_torque;
  TorqueRange r;
  if (dc_motor(a)) {
    const double speed = a.gear_ratio * omega / a.no_load_speed;  // signed motor speed over ω0
    const double current = peak * a.current_limit / a.stall_current;
    r.hi = std::clamp(peak * (1.0 - speed), -current, current);
    r.lo = std::clamp(-peak * (1.0 + speed), -current, current);
  } else {
    double forward = peak;  // in the direction of motion
    if (std::isfinite(a.no_load_speed))
      forward = std::max(0.0, peak * (1.0 - a.gear_ratio * std::abs(omega) / a.no_load_speed));
    r.hi = omega > 0 ? forward : peak;
    r.lo = omega < 0 ? -forward : -peak;
  }
  const double limit = std::min(a.torque_limit, extra_limit);
  r.hi = std::clamp(r.hi, -limit, limit);
  r.lo = std::clamp(r.lo, -limit, limit);
  return r;
}

// Motor speed |G·ω| (the joint speed for an actuator without a gearbox).
inline double motor_speed(const Actuator& a, double omega) noexcept { return std::abs(a.gear_ratio * omega); }

// The actuators of all NI inputs with their state: the delay lines and the lagged torques.
template <int NI>
class ActuatorBank {
 public:
  ActuatorBank(const std::array<Actuator, NI>& actuators, double extra_limit) noexcept
      : actuators_(actuators), extra_limit_(extra_limit) {
    for (auto& slot : history_) slot.setZero();
    delayed_.setZero();
    lagged_.setZero();  // the actuators are at rest before the first command
  }

  // A new control sample: u_cmd enters the delay lines; the delayed command drives the lag (which
  // follows it at once when there is no lag).
  void command(const Vec<NI>& u_cmd) noexcept {
    history_[head_] = u_cmd;
    for (int i = 0; i < NI; ++i) {
      const int d = std::clamp(actuators_[i].delay, 0, max_actuator_delay);
      delayed_(i) = history_[(head_ + capacity - d) % capacity](i);
      if (!(actuators_[i].lag > 0)) lagged_(i) = delayed_(i);
    }
    head_ = (head_ + 1) % capacity;
  }

  // The applied inputs at joint velocities ω: the lagged torques clipped to the torque range.
  // `limited(i)` is set when input i was clipped.
  void apply(const Vec<NI>& omega, Vec<NI>& u, std::array<bool, NI>& limited) const noexcept {
    for (int i = 0; i < NI; ++i) {
      const TorqueRange r = torque_range(actuators_[i], omega(i), extra_limit_);
      u(i) = std::clamp(lagged_(i), r.lo, r.hi);
      limited[i] = lagged_(i) > r.hi || lagged_(i) < r.lo;
    }
  }

  // The lag over h seconds with the delayed command held (zero-order hold), solved exactly:
  // y ← c + (y − c)·exp(−h/T).
  void advance(double h) noexcept {
    for (int i = 0; i < NI; ++i)
      if (actuators_[i].lag > 0)
        lagged_(i) = delayed_(i) + (lagged_(i) - delayed_(i)) * std::exp(-h / actuators_[i].lag);
  }

  // Whether the applied input can change within a control sample (so the plant must re-apply
  // it at every integration step): a lag, or a limit that depends on the joint velocity.
  bool varies_within_sample() const noexcept {
    for (const auto& a : actuators_)
      if (a.lag > 0 || speed_dependent(a)) return true;
    return false;
  }
  bool needs_velocity() const noexcept {
    for (const auto& a : actuators_)
      if (speed_dependent(a)) return true;
    return false;
  }

  const Vec<NI>& delayed() const noexcept { return delayed_; }
  const Vec<NI>& lagged() const noexcept { return lagged_; }
  const Actuator& actuator(int i) const noexcept { return actuators_[i]; }
  double extra_limit() const noexcept { return extra_limit_; }

 private:
  static constexpr int capacity = max_actuator_delay + 1;
  static bool speed_dependent(const Actuator& a) noexcept {
    return std::isfinite(a.no_load_speed) && std::isfinite(a.stall_torque);
  }

  std::array<Actuator, NI> actuators_;
  double extra_limit_;
  std::array<Vec<NI>, capacity> history_;
  int head_ = 0;
  Vec<NI> delayed_, lagged_;
};

}  // namespace pcdgen
