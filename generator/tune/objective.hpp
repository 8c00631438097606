#pragma once
// The robust objective and the constraints every candidate is held to (docs/tuning.md).
//
// Objective: the q-quantile (nearest rank, as the simulator's own statistics) of t_stop over the
// sample, a run that did not stop counting as t_final, so a setting cannot look fast by failing.
//
// Constraints: a table of named checks, each reading a candidate's certification and its
// rollouts and giving a value, its limit and whether it holds. A new physical limit (traction,
// where the plant models it) is one more entry of constraint_table() reading one more field of
// RunOutcome.
#include <functional>
#include <string>
#include <vector>

#include "tune/certification.hpp"
#include "tune/rollouts.hpp"

namespace pcdgen {

double t_stop_quantile(const Rollouts& r, double quantile);

struct ConstraintLimits {
  double max_limited_fraction = 0.02;  // of any run's samples with a command at its actuator limit
  // Of any run's samples beyond traction (some contact needing more than μN), where the spec has a
  // traction block. Negative: the spec's own level, i.e. the worst run of the spec's setting on
  // the optimisation sample (tune() fixes it once that setting has run).
  double max_traction_fraction = -1;
};

struct ConstraintCheck {
  std::string name;
  double value = 0, limit = 0;
  bool holds = false;
};

struct Constraint {
  std::string name, meaning;
  bool pbsc_only = false;
  bool traction_only = false;  // checked only where the runs report traction
  std::function<ConstraintCheck(const Certification&, const Rollouts&, const ConstraintLimits&)> check;
};

const std::vector<Constraint>& constraint_table();

// Every constraint of the table that applies to `controller`, in table order.
std::vector<ConstraintCheck> check_constraints(const std::string& controller, const Certification& c, const Rollouts& r,
                                               const ConstraintLimits& limits);

}  // namespace pcdgen
