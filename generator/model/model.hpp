#pragma once
// The symbolic model of a spec: coordinates q = (s, r), velocities, parameters, inertia M(r),
// the constraint on s, generalized forces, and the control goal, all as GiNaC expressions.
// Built once (model/build_model.hpp) and consumed read-only by analysis, reports and emission.
#include <ginac/ginac.h>

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/obstacles.hpp"
#include "spec/diagnostic.hpp"
#include "spec/given.hpp"

namespace pcdgen {

struct NamedSymbol {
  std::string name;
  // GiNaC::symbol, not realsymbol: GiNaC's term order follows type-information addresses either
  // way; pcdgen never prints in that order (symbolic/canonical_order.hpp).
  GiNaC::symbol symbol;
  SourceLocation where;
};

struct ParameterSymbol {
  NamedSymbol name;
  double value = 0;  // default (SI units)
  std::string unit, description;
  int agent = 0;  // 1-based agent index for per-agent parameters, 0 if shared
  // Sec. IV-D: an inertial parameter the controller knows only within [lower, upper] (the spec's
  // `uncertain`); fraction > 0: the bounds are value·(1 ∓ fraction), for each agent's own value.
  bool uncertain = false;
  double lower = 0, upper = 0, fraction = 0;
  SourceLocation uncertain_where;
  bool spread = true;  // false: realism's parameter_spread leaves it nominal (the spec's `spread: false`)
};

// The bounds of an uncertain parameter at its value (fraction > 0: relative ones).
void set_uncertain_bounds(ParameterSymbol& p);

// What one controller aims at: q_d (its own target block over control.target), which coordinates
// the spec fixed (formations float s), its gain overrides, and its stopping rule (Sec. IV-A, IV-B).
// bs, kp or kd as one controller sets it (control.pbvc.gains, control.pbsc.gains): one value for
// every coordinate (scalar) or one per coordinate, each positive; where: the spec's entry.
struct DiagonalOverride {
  std::vector<double> values;
  bool scalar = false;
  SourceLocation where;
};

struct ControllerGoal {
  std::vector<GiNaC::ex> target;
  std::vector<bool> given;
  // Scalar gains of control.gains this controller sets to its own value (a scalar bs, kp or kd
  // among them when control.gains gives it as a scalar, the symbol expressions may use).
  std::vector<std::pair<std::string, double>> gains;
  std::map<std::string, DiagonalOverride> diagonal;  // its own bs, kp, kd
  Given<StopCriterion> stop;
};

struct ControlGoal {
  bool present = false;
  std::vector<GiNaC::ex> target;   // q_d, one per coordinate (s then r); empty if not given
  std::vector<bool> target_given;  // which coordinates the spec fixed (formations float s)
  // Per shape coordinate: left free (control.free): no target, kp = 0 (only damped), left out of
  // the shape error and the PBSC's settling; M and As do not depend on it.
  std::vector<bool> r_free;
  GiNaC::ex phi_s = 0;                                    // navigation potential ϕs(s)
  std::string phi_s_origin;                               // "expression" | "formation (eq. 36)" | "quadratic default"
  std::vector<ParameterSymbol> gains;                     // scalar gains and profile parameters (ks, w, ...)
  std::map<std::string, std::vector<double>> gain_lists;  // per-coordinate gains (bs, kp, kd)
  ControllerGoal pbvc, pbsc;                              // what each controller aims at
  std::vector<GiNaC::ex> pbvc_profile;                    // r_o(t), one per shape coordinate
  std::vector<std::vector<GiNaC::ex>> pbsc_switching;     // switching set {r_σ}
  Given<SwitchingThresholds> pbsc_thresholds;             // Th. 3, as the spec gives them (separation: D)
  std::optional<ObstacleSetup> obstacles;                 // control.obstacles: ϕs has their barriers
  SourceLocation where;
};

// One input's actuator (spec actuation.actuators; runtime/pcdgen/actuators.hpp has the semantics).
// An input the spec leaves out is an ideal actuator (given = false).
struct ActuatorSetup {
  Actuator actuator;
  bool given = false;
  SourceLocation where;
};

struct SimulationSetup {
  std::vector<GiNaC::ex> q0, dq0;  // one per coordinate (default 0)
  double t_final = 20, dt = 1e-3;
  double control_rate = 0;  // Hz; 0 = control at every integration step
  RealismSettings realism;  // Sec. V-D effects (runtime/pcdgen/realism.hpp); enabled: the spec has them
  SourceLocation where;
};

// The freedom `pcdgen design` has (spec key `design`): how many switching configurations to
// place (0: as many as the spec's switching set) and which PBVC profile gains to vary.
struct DesignVariable {
  std::string name;
  GiNaC::symbol symbol;  // the gain's symbol in the profile
  double lower = 0, upper = 0;
  double value = 0;  // the spec's own (hand-chosen) value
  SourceLocation where;
};

struct DesignSetup {
  int points = 0;
  double window = 0;  // [s]; 0: simulation.t_final
  std::vector<DesignVariable> vary;
  SourceLocation where;
};

// The spec's traction block over the stacked system (model/build_traction.cpp): per contact its
// normal force N(P, q) and the components of the force it must transmit, in P, q, q̇, the inputs
// and the constraint rows' multipliers λ (one symbol per row of As, stacked agent by agent).
struct Contact {
  std::string name;  // a formation's: the robot's contact name and the agent's index (right2)
  GiNaC::ex normal;
  std::vector<GiNaC::ex> force;
  double mu = 0;
  SourceLocation where;
};

struct TractionSetup {
  std::vector<NamedSymbol> multipliers;  // λ of row i of As; empty without a traction block
  std::vector<Contact> contacts;
  double command_margin = 0;  // the controller's traction-limited command by default (> 0), or off
};

struct Model {
  std::string system, file, description;
  int agent_count = 0;  // 0: a single system; N: N stacked agents (paper Sec. V-C ordering)

  std::vector<NamedSymbol> s, r;    // coordinates
  std::vector<NamedSymbol> ds, dr;  // their velocities, named by the rule d<coordinate>
  std::vector<ParameterSymbol> parameters;
  std::vector<NamedSymbol> inputs;
  std::vector<ActuatorSetup> actuators;  // one per input, in input order
  GiNaC::symbol time{"t"};

  GiNaC::matrix M;                               // n x n inertia, eq. (8)
  GiNaC::ex V = 0;                               // potential energy V(q)
  GiNaC::matrix constraint_s;                    // p x (n-m): the constraint's action on s, eq. (3) ("As")
  std::vector<SourceLocation> constraint_where;  // per row
  SourceLocation inertia_where;
  GiNaC::matrix tau;                                // n x 1 generalized forces τ(q, u)
  std::vector<std::pair<double, double>> r_bounds;  // per shape coordinate (defaults if absent)
  std::vector<bool> r_bounded;
  // Per shape coordinate: an angle, compared modulo 2π with its targets (model/build_angles.cpp:
  // declared in coordinates.angles, or inferred from 2π-periodic dynamics).
  std::vector<bool> r_is_angle;
  // The unit of each coordinate (q order) and input (model/build_units.cpp: the spec's `units`
  // block, "rad" for the angles above); "" where the spec does not say.
  std::vector<std::string> q_units, input_units;
  ControlGoal control;
  SimulationSetup simulation;
  DesignSetup design;
  TractionSetup traction;

  unsigned n() const { return static_cast<unsigned>(s.size() + r.size()); }
  unsigned ns() const { return static_cast<unsigned>(s.size()); }
  unsigned nr() const { return static_cast<unsigned>(r.size()); }
  unsigned p() const { return constraint_s.rows(); }

  // Coordinates and velocities in the order q = [s; r].
  std::vector<GiNaC::ex> q() const;
  std::vector<GiNaC::ex> dq() const;
  std::vector<GiNaC::ex> r_symbols() const;
  std::vector<GiNaC::ex> dr_symbols() const;
  std::string coordinate_name(unsigned i) const;
  // Default parameter and gain values, for numeric evaluation.
  GiNaC::exmap parameter_values() const;
};

}  // namespace pcdgen
