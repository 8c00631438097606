// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The settings of a controller and of an emulated robot, one struct per concept, with its
// defaults written once. The generator reads them from a spec into these very structs (it
// includes this header, which needs neither Eigen nor anything else of the runtime), and the
// generated header writes them back as values of these structs, which the runtime then uses:
//   StopCriterion        control.pbvc.stop, control.pbsc.stop        Sec. IV-A, IV-B
//   SwitchingThresholds  control.pbsc.{delta_m, eps_v, ...}           Theorem 3, eq. (28)
//   RealismSettings      simulation.realism                          Sec. V-D
//   Actuator             actuation.actuators.<input>                 (the real-robot actuators)
// The key tables below name each field once for the spec reader, the command line, the
// generated code and the summary JSON.
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "pcdgen/version.hpp"

namespace pcdgen {

inline constexpr double unlimited = std::numeric_limits<double>::infinity();

// The stopping criterion: stop (PBVC: hold r at r_d; PBSC: switch to r_d) once κs ≤ ε1 = kappa
// and ϕs ≤ ε2 = phi (PBSC: the level δo of Theorem 3).
struct StopCriterion {
  double kappa = 1e-3;
  double phi = 1e-2;
};

// Theorem 3's switching rule, and one addition from practice. delta_m and eps_v are the spec's
// or computed at generation from the manifolds' separation D and the heuristic threshold εv* of
// Lemma 2's argument (the generated header's comment says which); separation = D − 2δm of
// condition (28). εv* is not a bound Lemma 2 proves: the proof's step ∫‖ṡ‖² ≥ ‖ṡ(tᵢ)‖ D fails
// when the time to travel D is free (generator/analysis/switching_thresholds.hpp).
struct SwitchingThresholds {
  double delta_m = 0.05;  // 2) dist(s, G_σ(i)) ≤ δm
  double eps_v = 0.05;    // 3) ‖ṡ‖ ≤ εv
  // Practice, not Theorem 3: also wait until r has settled at r_σ in position and rate, so the
  // r-loop's transient has died out. Off with settle = false.
  double eps_r = 0.05, eps_dr = 0.1;
  double manifold_separation = 0;  // D, the separation of the switching manifolds (0: unknown)
  double eps_v_bound = 0;          // the heuristic threshold εv* (0: unknown); εv ≥ εv* is allowed but flagged
  double separation = 0;           // (28): only σ' with dist(s, Ḡσ') ≥ D − 2δm
  bool settle = true;
};

// The effects of a real robot for emulated experiments (runtime/pcdgen/realism.hpp).
struct RealismSettings {
  double parameter_spread = 0;          // plant parameter p·(1 + U(−spread, spread)), nominal p for the controller
  double noise_s = 0, noise_r = 0;      // Gaussian σ of the measured s and r
  double quantum_s = 0, quantum_r = 0;  // measurement quantisation steps (0: none)
  double velocity_filter_hz = 0;        // first-order low-pass cut-off on differentiated poses (0: none)
  double u_max = unlimited;             // |u_i| ≤ u_max, an actuator torque limit
  double coulomb = 0;                   // Coulomb friction on each actuator, in input units
  bool enabled = false;
  unsigned seed = 1;
};

// Sec. IV-D's controllers and the plant's inertial-parameter error (runtime/pcdgen/robust_control.hpp).
struct RobustnessSettings {
  double inertia_error = 0;     // the plant's uncertain parameters are nominal·(1 ± x), the sign drawn from the seed
  double adaptation_gain = 1;   // γ of the adaptive PBVC: Γ = γ diag((upper − lower)²)
  double sliding_gain = -1;     // η of the robust PBSC; negative: the bound on σ̄(Q̃sr) at each state
  double sliding_layer = 0.05;  // φ of sat(νs/φ), in the units of νs, once r has settled
};

// The longest transport delay, in control samples: the actuators' ring buffer has a fixed
// capacity so the plant never allocates.
inline constexpr int max_actuator_delay = 64;

// One input's actuator (runtime/pcdgen/actuators.hpp); the defaults are an ideal actuator (no
// limit, no lag, no delay).
struct Actuator {
  double torque_limit = unlimited;   // |u| ≤ torque_limit at the joint
  double gear_ratio = 1;             // G: motor speed = G·ω, joint torque = G·motor torque
  double stall_torque = unlimited;   // τs [N m] at the motor
  double no_load_speed = unlimited;  // ω0 [rad/s] at the motor
  // The DC-motor model (with current_limit): the motor's stall current Is [A] at the supply
  // voltage and the driver's current limit [A]; its torque is then kt·i = τs·i/Is.
  double stall_current = unlimited;
  double current_limit = unlimited;
  double lag = 0;  // time constant [s] of the applied torque (0: none)
  // The motor's rotor inertia J_r [kg m²] at the motor side: the generator adds its reflected
  // inertia J_r·G² along the input's joint velocity to the model's inertia (model/build_setup.cpp),
  // so the plant and the controller both carry it; the runtime does not use it.
  double rotor_inertia = 0;
  // η in (0, 1]: the gearbox passes η·G times the motor torque to the joint (the speed ratio stays G),
  // so every torque the motor line allows at the joint is scaled by η (actuators.hpp).
  double gear_efficiency = 1;
  int delay = 0;  // transport delay [control samples], 0 … max_actuator_delay
};

// A number field of a settings struct that a spec may set: its C++ name, its spec key, its
// command-line flag (empty: none), and what must hold of a value given for it. Each table lists
// its fields in declaration order, so the generator can write them as designated initializers.
enum class Sign { positive, non_negative };
template <class Settings>
struct NumberField {
  std::string_view name;
  std::string_view key;
  std::string_view flag;
  double Settings::*member;
  Sign sign;
  std::string_view help;
};

inline constexpr std::array<NumberField<StopCriterion>, 2> stop_fields = {{
    {"kappa", "kappa", "", &StopCriterion::kappa, Sign::positive, "ε1: stop once κs ≤ kappa"},
    {"phi", "phi", "", &StopCriterion::phi, Sign::positive, "ε2 (PBSC: δo): stop once ϕs ≤ phi"},
}};

// The spec's `separation` is the manifolds' D; the generator derives separation = D − 2δm from it.
inline constexpr std::array<NumberField<SwitchingThresholds>, 5> switching_fields = {{
    {"delta_m", "delta_m", "delta-m", &SwitchingThresholds::delta_m, Sign::non_negative,
     "PBSC: strip half-width δm around the switching manifold"},
    {"eps_v", "eps_v", "eps-v", &SwitchingThresholds::eps_v, Sign::non_negative, "PBSC: switch only when ‖νs‖ ≤ εv"},
    {"eps_r", "eps_r", "eps-r", &SwitchingThresholds::eps_r, Sign::non_negative,
     "PBSC: switch only when |r − rσ| ≤ εr"},
    {"eps_dr", "eps_dr", "eps-dr", &SwitchingThresholds::eps_dr, Sign::non_negative,
     "PBSC, practice: also wait for max|dr| ≤ x"},
    {"manifold_separation", "separation", "", &SwitchingThresholds::manifold_separation, Sign::non_negative,
     "PBSC: separation D of the switching manifolds"},
}};

inline constexpr std::array<NumberField<RealismSettings>, 8> realism_fields = {{
    {"parameter_spread", "parameter_spread", "param-spread", &RealismSettings::parameter_spread, Sign::non_negative,
     "plant parameters scaled by 1 + U(-x, x) (controller keeps nominal values)"},
    {"noise_s", "noise_s", "noise-s", &RealismSettings::noise_s, Sign::non_negative,
     "Gaussian noise σ on the measured s"},
    {"noise_r", "noise_r", "noise-r", &RealismSettings::noise_r, Sign::non_negative,
     "Gaussian noise σ on the measured r"},
    {"quantum_s", "quantum_s", "quantum-s", &RealismSettings::quantum_s, Sign::non_negative,
     "quantisation step of the measured s"},
    {"quantum_r", "quantum_r", "quantum-r", &RealismSettings::quantum_r, Sign::non_negative,
     "quantisation step of the measured r"},
    {"velocity_filter_hz", "velocity_filter_hz", "velocity-filter", &RealismSettings::velocity_filter_hz,
     Sign::non_negative, "low-pass cut-off [Hz] on differentiated poses"},
    {"u_max", "u_max", "u-max", &RealismSettings::u_max, Sign::non_negative, "input saturation |u| ≤ x (0: none)"},
    {"coulomb", "coulomb", "coulomb", &RealismSettings::coulomb, Sign::non_negative,
     "Coulomb friction on each actuator, in input units"},
}};

// delay is a whole number of samples and read on its own.
inline constexpr std::array<NumberField<Actuator>, 9> actuator_fields = {{
    {"torque_limit", "torque_limit", "", &Actuator::torque_limit, Sign::positive, "|u| ≤ torque_limit at the joint"},
    {"gear_ratio", "gear_ratio", "", &Actuator::gear_ratio, Sign::positive, "motor speed = G·ω"},
    {"stall_torque", "stall_torque", "", &Actuator::stall_torque, Sign::positive, "τs [N m] at the motor"},
    {"no_load_speed", "no_load_speed", "", &Actuator::no_load_speed, Sign::positive, "ω0 [rad/s] at the motor"},
    {"stall_current", "stall_current", "", &Actuator::stall_current, Sign::positive, "Is [A] of the motor"},
    {"current_limit", "current_limit", "", &Actuator::current_limit, Sign::positive,
     "the driver's current limit [A]: the DC-motor model"},
    {"lag", "lag", "", &Actuator::lag, Sign::non_negative, "time constant [s] of the applied torque"},
    {"rotor_inertia", "rotor_inertia", "", &Actuator::rotor_inertia, Sign::non_negative,
     "J_r [kg m^2] of the motor's rotor: J_r·G² is added to the inertia along the input's joint"},
    {"gear_efficiency", "gear_efficiency", "", &Actuator::gear_efficiency, Sign::positive,
     "η in (0, 1]: the joint gets η·G times the motor torque"},
}};

// What a number given to the simulator must be, on its command line, pcdgen's, or as a keyword of
// Python's simulate(): one rule per option, so the three front ends accept the same values. NaN
// fails every rule (each test is written so that NaN makes it false).
struct NumberRule {
  double lower = 0;
  bool lower_open = false;  // v > lower (else v ≥ lower)
  double upper = unlimited;
  bool upper_open = false;  // v < upper (else v ≤ upper)
  bool infinity = false;    // +∞ is allowed (a bound that is off)
  bool negative = false;    // no lower end at all (lower is ignored)
};

inline constexpr NumberRule positive_number{0, true};
inline constexpr NumberRule non_negative_number{};
inline constexpr NumberRule rule_for(Sign s) { return s == Sign::positive ? positive_number : non_negative_number; }

inline std::string short_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

// What a value of rule r must be, e.g. "a finite number > 0".
inline std::string rule_text(const NumberRule& r) {
  std::string want = r.infinity ? "a number" : "a finite number";
  if (!r.negative) want += (r.lower_open ? " > " : " ≥ ") + short_number(r.lower);
  if (r.upper != unlimited) want += (r.upper_open ? " and < " : " and ≤ ") + short_number(r.upper);
  if (r.infinity) want += ", or inf";
  return want;
}

inline bool satisfies(const NumberRule& r, double v) {
  const bool finite = std::isfinite(v) || (r.infinity && v == unlimited);
  const bool low = r.negative ? !std::isnan(v) : (r.lower_open ? v > r.lower : v >= r.lower);
  const bool high = r.upper_open ? v < r.upper : v <= r.upper;
  return finite && low && high;
}

// The simulator's own number options (the switching and realism fields above add theirs).
struct NumberOption {
  std::string_view flag;
  NumberRule rule;
  std::string_view help;
};

inline constexpr std::array<NumberOption, 17> simulator_number_options = {{
    {"t-final", positive_number, "simulated time [s]"},
    {"dt", positive_number, "integration step [s]"},
    {"rate", positive_number, "control rate [Hz]"},
    {"separation", non_negative_number, "PBSC: D − 2δm of condition (28)"},
    {"mc-box-s", non_negative_number, "Monte Carlo: s(0) uniform in s0 ± x per coordinate"},
    {"mc-box-r", non_negative_number, "Monte Carlo: r(0) uniform in r0 ± x per coordinate"},
    {"mc-position-tol", {0, false, unlimited, false, true}, "Monte Carlo success: final position error ≤ x"},
    {"mc-heading-tol", non_negative_number, "Monte Carlo success: every final shape error ≤ x rad"},
    {"divergence-bound", {0, true, unlimited, false, true}, "the largest |q_i| or |v_i| that is not divergence"},
    {"constraint-tol", {0, false, unlimited, false, true}, "‖As ṡ‖ beyond which the run stops"},
    {"inertia-error", {0, false, 1, true}, "the plant's uncertain parameters nominal·(1 ± x), x in [0, 1)"},
    {"adaptation-gain", non_negative_number, "adaptive PBVC: γ"},
    {"sliding-gain", {0, false, unlimited, false, false, true}, "robust PBSC: η (negative: the generated bound)"},
    {"sliding-layer", positive_number, "robust PBSC: φ of sat(νs/φ)"},
    {"stop-phi", positive_number, "the stopping rule's level on ϕs (PBVC: ε2, PBSC: δo) of the controller run"},
    {"friction", {0, true, 10, false}, "MuJoCo plant: the sliding friction of every geom that has friction"},
    {"traction-limit",
     {0, true, 1, false},
     "scale each command so that every contact needs at most MARGIN·μN (the spec's traction block)"},
}};

// The rule of any number option of the simulator, by flag (without "--"); none for an unknown flag.
inline std::optional<NumberRule> number_option_rule(std::string_view flag) {
  for (const auto& o : simulator_number_options)
    if (o.flag == flag) return o.rule;
  for (const auto& f : switching_fields)
    if (!f.flag.empty() && f.flag == flag) return rule_for(f.sign);
  for (const auto& f : realism_fields)
    if (f.flag == flag)  // u_max: 0 and +∞ both mean no saturation
      return f.member == &RealismSettings::u_max ? NumberRule{0, false, unlimited, false, true} : rule_for(f.sign);
  return std::nullopt;
}

// A run's length: at most max_samples control samples and max_substeps integration steps per
// sample, so every count fits its integer and a recording sized by it can be bounded before it is
// allocated. Empty when fine, else what is wrong.
inline constexpr double max_samples = 1e9;
inline constexpr double max_substeps = 1e6;
inline std::string run_length_problem(double t_final, double dt, double control_period) {
  const double period = control_period > 0 ? control_period : dt;
  const double samples = t_final / period, substeps = period / dt;
  if (!(samples <= max_samples))
    return "t_final / control period gives " + short_number(samples) + " samples, more than the limit of " +
           short_number(max_samples);
  if (!(substeps <= max_substeps))
    return "control period / dt gives " + short_number(substeps) + " integration steps per sample, more than " +
           short_number(max_substeps);
  return {};
}

// u_max = 0 in a spec or on the command line means no saturation.
inline void set_realism_field(RealismSettings& r, double RealismSettings::*member, double value) noexcept {
  r.*member = (member == &RealismSettings::u_max && !(value > 0)) ? unlimited : value;
}

}  // namespace pcdgen
