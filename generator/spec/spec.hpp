#pragma once
// The spec file as read: names, numbers and expression *texts* with their source locations.
// Nothing here is symbolic; generator/model turns a Spec into GiNaC expressions.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "spec/diagnostic.hpp"
#include "spec/given.hpp"
#include "spec/obstacles_block.hpp"
#include "spec/plant_block.hpp"

namespace pcdgen {

struct Name {
  std::string text;
  SourceLocation where;
};

struct ExprText {
  std::string text;
  SourceLocation where;  // location of the first character of the expression
  // Source line/column of each character of `text` where the reader could align them (YAML folds
  // multi-line and block scalars, so offsets in `text` are not columns). May be empty.
  std::vector<std::pair<int, int>> positions;
};

// The source location of character `offset` of an expression text.
SourceLocation location_of(const ExprText& text, std::size_t offset);

// An inertial parameter the controller does not know exactly (Sec. IV-D): its true value lies in
// [lower, upper], or (relative) within value·(1 ∓ fraction), for each agent's own value.
struct ParameterUncertainty {
  bool relative = false;
  double fraction = 0, lower = 0, upper = 0;
  SourceLocation where;
};

struct Parameter {
  Name name;
  double value = 0.0;
  std::string unit;
  std::string description;
  std::optional<ParameterUncertainty> uncertain;  // the spec's `uncertain:` (system parameters only)
  // `spread: false`: a constant of nature or a known dimension (g, a measured length) that the
  // simulator's parameter spread (realism's parameter_spread) leaves at its value.
  bool spread = true;
};

// A value given once for the whole system, or (in a multi-agent spec) once per agent.
struct AgentValues {
  std::vector<ExprText> values;  // size 1 (shared) or the agent count
  SourceLocation where;
};

struct Agents {
  int count = 0;  // 0: a single system, no stacking
  SourceLocation where;
  std::map<std::string, std::vector<double>> parameters;  // per-agent parameter values
  std::map<std::string, SourceLocation> parameter_where;
};

// One input's actuator (actuation.actuators.<input>); absent keys are an ideal actuator's.
struct ActuatorSpec {
  Name input;  // a declared input, or (multi-agent) an indexed one such as u_right2
  Given<Actuator> actuator;
};

struct Actuation {
  std::vector<ActuatorSpec> actuators;
  std::vector<Name> inputs;
  std::vector<ExprText> tau;                    // list form: one entry per coordinate (s then r)
  std::map<std::string, ExprText> tau_by_name;  // map form: coordinate -> generalized force
  SourceLocation where;
};

struct Bound {
  ExprText lower, upper;
};

struct Formation {
  std::string graph;                       // ring | complete | path | edges
  std::vector<std::pair<int, int>> edges;  // 1-based agent indices (graph: edges)
  ExprText gain;
  std::vector<Name> position;                  // the model's planar coordinates, e.g. [x, y]
  std::vector<std::vector<ExprText>> offsets;  // one offset vector per agent
  SourceLocation where;
};

// bs, kp or kd given per coordinate in a controller's own gains (control.pbvc.gains.kp: [..]).
struct GainList {
  std::vector<double> values;
  SourceLocation where;                 // the list
  std::vector<SourceLocation> entries;  // each value
};

struct PbvcSpec {
  bool present = false;
  std::vector<Parameter> gains;                // overrides of control.gains for this controller
  std::map<std::string, GainList> gain_lists;  // bs/kp/kd overrides given per coordinate
  std::map<std::string, ExprText> profile;     // r coordinate -> r_o(t)
  std::map<std::string, AgentValues> target;   // overrides of control.target for PBVC
  Given<StopCriterion> stop;
  SourceLocation where;
};

struct PbscSpec {
  bool present = false;
  std::vector<Parameter> gains;
  std::map<std::string, GainList> gain_lists;
  std::vector<std::map<std::string, ExprText>> switching;  // the set {r_1 … r_ps}
  std::map<std::string, AgentValues> target;
  // Th. 3 thresholds (δm, εv, the manifolds' separation D) and the practice additions (εr, εṙ,
  // settle); the spec's `separation` is D, kept in manifold_separation.
  Given<SwitchingThresholds> thresholds;
  Given<StopCriterion> stop;
  SourceLocation where;
};

struct Control {
  bool present = false;
  std::map<std::string, AgentValues> target;              // coordinate -> desired value
  std::vector<Name> free;                                 // shape coordinates with no target (control.free)
  std::optional<ExprText> potential;                      // ϕs(s) as an expression
  std::optional<Formation> formation;                     // ϕs of eq. (36)
  std::optional<ObstaclesSpec> obstacles;                 // control.obstacles (docs/obstacles.md)
  std::vector<Parameter> gains;                           // named scalars usable in expressions
  std::map<std::string, std::vector<double>> gain_lists;  // bs/kp/kd given per coordinate
  PbvcSpec pbvc;
  PbscSpec pbsc;
  SourceLocation where;
};

struct Simulation {
  bool present = false;
  Given<RealismSettings> realism;  // value.enabled: the spec has a simulation.realism block
  std::map<std::string, AgentValues> q0, dq0;
  std::optional<double> t_final, dt, control_rate;
  SourceLocation where;
};

// What `pcdgen design` may choose (Theorem 4 made constructive): the number of switching
// configurations and the profile gains to vary, each within a range.
struct DesignRange {
  Name name;
  double lower = 0, upper = 0;
};

struct DesignSpec {
  bool present = false;
  std::optional<int> points;      // switching configurations to place
  std::optional<double> window;   // [s] horizon of the profile's excitation Gramian
  std::vector<DesignRange> vary;  // PBVC profile gains
  SourceLocation where;
};

// The `traction` block (spec/traction_block.hpp): the friction coefficient μ and, per wheel or
// contact, the normal force N and the force the plant needs there. The ideal plant cannot slip,
// so the simulator reports the samples where |F| > μN (runtime/pcdgen/traction.hpp).
struct TractionContact {
  Name name;  // a formation's reports add the agent's index (right2)
  // N: an expression in the parameters and q, the spec's mass distribution.
  ExprText normal;
  // The force the contact must transmit, by components along orthogonal directions of the ground:
  // |F|² = Σ force_i². Expressions in the parameters, q, q̇, the inputs and the Pfaffian
  // constraints' multipliers lambda1 … lambdap (the force each constraint row has to supply).
  std::vector<ExprText> force;
  std::optional<double> mu;  // this contact's μ, else the block's
};

// One entry of the `units` block: a coordinate or an input and the unit its values have ("m",
// "rad", "N m"); text checked by read_units_block, only ever written into JSON.
struct UnitSpec {
  Name name;
  std::string unit;
  SourceLocation where;  // of the unit's text
};

struct TractionSpec {
  bool present = false;
  double mu = 0;  // Coulomb coefficient of static friction, > 0
  // > 0: the controller's traction-limited command by default, commands kept within this
  // fraction of μN at every contact (runtime/pcdgen/traction_limit.hpp); 0: off.
  double command_margin = 0;
  std::vector<TractionContact> contacts;
  SourceLocation where;
};

struct Spec {
  std::string file;
  // The bytes that were parsed and their content hash (io/content_hash.hpp): a spec is read once,
  // so the stamp in reports and generated code is the hash of exactly what was analysed, also
  // when the spec comes from a pipe.
  std::string source, content_hash;
  Name system;
  std::string description;
  std::vector<Parameter> parameters;
  std::vector<Name> s, r;  // the model's coordinates (per agent, when agents.count > 0)
  // coordinates.angles: the shape coordinates that are angles, the full list (absent: inferred).
  std::optional<std::vector<Name>> angles;
  std::optional<ExprText> kinetic_energy;
  std::optional<std::vector<std::vector<ExprText>>> inertia_matrix;
  SourceLocation inertia_where;
  std::optional<ExprText> potential_energy;
  std::vector<ExprText> constraints;
  Actuation actuation;
  std::map<std::string, Bound> bounds;
  Agents agents;
  Control control;
  Simulation simulation;
  DesignSpec design;
  std::optional<PlantBlock> plant;  // a MuJoCo plant for `simulate --plant mujoco`
  TractionSpec traction;
  std::vector<UnitSpec> units;  // the `units` block, in file order
};

}  // namespace pcdgen
