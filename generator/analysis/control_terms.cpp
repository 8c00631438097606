#include "analysis/control_terms.hpp"

#include <fmt/format.h>

#include <tuple>

#include "analysis/barrier_factor.hpp"
#include "analysis/numeric.hpp"
#include "spec/diagnostic.hpp"
#include "symbolic/linear_algebra.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;

std::vector<double> diagonal_gain(const Model& model, const std::string& name, unsigned size,
                                  std::vector<SpecError>& errors) {
  const ControlGoal& c = model.control;
  auto positive = [&](std::vector<double> v) {
    for (double x : v)
      if (!(x > 0)) {
        errors.emplace_back(c.where, fmt::format("control.gains.{} must be positive (got {})", name, x));
        break;
      }
    return v;
  };
  const auto list = c.gain_lists.find(name);
  if (list != c.gain_lists.end()) {
    if (list->second.size() != size)
      errors.emplace_back(c.where, fmt::format("control.gains.{} has {} values; it needs {} (or one scalar)", name,
                                               list->second.size(), size));
    return positive(list->second);
  }
  for (const auto& g : c.gains)
    if (g.name.name == name) return positive(std::vector<double>(size, g.value));
  errors.emplace_back(c.where, fmt::format("control.gains needs '{}' (the {} gain of eq. {})", name,
                                           name == "bs"   ? "damping"
                                           : name == "kp" ? "proportional"
                                                          : "derivative",
                                           name == "bs" ? "19" : "24-25"));
  return std::vector<double>(size, 0.0);
}

// A controller's own entries of gain `name`: its override (a scalar for every coordinate, or a list
// whose length was checked for kp and kd when the model was built), else the shared ones.
std::vector<double> own_gain(const ControllerGoal& goal, const std::string& name, const std::vector<double>& shared,
                             const char* controller, std::vector<SpecError>& errors) {
  const auto it = goal.diagonal.find(name);
  if (it == goal.diagonal.end()) return shared;
  const DiagonalOverride& o = it->second;
  if (o.scalar) return std::vector<double>(shared.size(), o.values.front());
  if (o.values.size() != shared.size())
    errors.emplace_back(o.where, fmt::format("control.{}.gains.{} has {} values; it needs {} (or one scalar)",
                                             controller, name, o.values.size(), shared.size()));
  return o.values;
}

}  // namespace

ControlTerms derive_control_terms(const Model& model, const Decomposition& d, bool allow_geometric_phase) {
  std::vector<SpecError> errors;
  const unsigned n = model.n(), ns = model.ns(), nr = model.nr(), ni = static_cast<unsigned>(model.inputs.size());
  const SourceLocation spec_start{model.file, 1, 1};
  // "β ≠ 0" only when refuted with a witness; when β = 0 is not decided the controllers are still
  // not justified, so generation stops too, but says so (--allow-geometric-phase overrides both).
  if (d.beta_verdict == Truth::no && !allow_geometric_phase)
    errors.emplace_back(model.inertia_where,
                        "β ≠ 0 (Lemma 1 fails): the controllers of Theorems 2 and 3 need a passive "
                        "configuration decomposition; see the analysis report");
  if (d.beta_verdict == Truth::not_decided && !allow_geometric_phase)
    errors.emplace_back(model.inertia_where,
                        "β = 0 (Lemma 1) is not decided: the exact zero test could not decide an entry of β and no "
                        "witness of β ≠ 0 was found; the controllers of Theorems 2 and 3 need β = 0 (see the analysis "
                        "report; --allow-geometric-phase generates anyway)");
  // M, Hs or Hr not positive definite at a point inside the shape bounds (a witness, exact): the
  // laws (19), (24), (25) divide by Hs and Hr there and κ is no Lyapunov function; no flag
  // overrides this, the bounds or the kinetic energy must change.
  std::vector<Claim> definite = d.prop1;
  definite.insert(definite.begin(), d.structure.begin(), d.structure.end());
  for (const Claim& c : definite)
    if ((c.id == "M_positive_definite" || c.id == "Hs_spd" || c.id == "Hr_spd") && c.holds() == Truth::no)
      errors.emplace_back(
          model.inertia_where,
          fmt::format("{} is not {}positive definite inside the shape bounds{} ({}): the controllers of Theorems 2 "
                      "and 3 need M, Hs and Hr positive definite wherever r may go; narrow the bounds of the shape "
                      "coordinates or correct the kinetic energy (see the analysis report)",
                      c.id.substr(0, 2) == "M_" ? "M" : c.id.substr(0, 2),
                      c.id.substr(0, 2) == "M_" ? "" : "symmetric ",
                      c.witness ? fmt::format(": {} = {} at {}", c.witness->entry, c.witness->value, c.witness->point)
                                : std::string(),
                      c.id.substr(0, 2) == "M_" ? "Sec. II fails there" : "Prop. 1 fails there"));
  if (!model.control.present)
    errors.emplace_back(spec_start, "the spec has no 'control' block: the controllers need gains, a target and ϕs");
  if (ni == 0) errors.emplace_back(spec_start, "actuation.inputs is empty: there is nothing to control with");
  if (!errors.empty()) throw SpecErrors(errors);

  ControlTerms t;
  t.B = matrix(n, ni);
  t.tau0 = matrix(n, 1);
  GiNaC::exmap zero_inputs;
  for (const auto& u : model.inputs) zero_inputs[u.symbol] = 0;
  for (unsigned i = 0; i < n; ++i) {
    for (unsigned j = 0; j < ni; ++j)
      if (model.tau(i, 0).has(model.inputs[j].symbol))  // each robot's τ has its own inputs only
        t.B(i, j) = simplify(model.tau(i, 0).diff(as_symbol(model.inputs[j].symbol)));
    t.tau0(i, 0) = simplify(model.tau(i, 0).subs(zero_inputs));
  }
  t.StB = simplify_matrix(d.S.transpose().mul(t.B));
  const RowReduction rr = row_reduce(t.StB);
  t.fully_actuated = rr.pivot_columns.size() == t.StB.rows();
  if (!t.fully_actuated)
    errors.emplace_back(model.control.where.line ? model.control.where : spec_start,
                        fmt::format("the inputs do not actuate D fully: rank SᵀB = {} < n - p = {} (Sec. IV assumes "
                                    "(us, ur) arbitrarily assignable)",
                                    rr.pivot_columns.size(), t.StB.rows()));
  const auto q = model.q();
  t.grad_V = matrix(n, 1);
  for (unsigned i = 0; i < n; ++i) t.grad_V(i, 0) = simplify(model.V.diff(as_symbol(q[i])));

  const ControlGoal& c = model.control;
  t.phi_s = c.phi_s;
  t.grad_phi = matrix(ns, 1);
  t.hess_phi = matrix(ns, ns);
  // A barrier-augmented ϕs by the product rule, unexpanded (analysis/barrier_factor.hpp).
  if (auto product = barrier_factor_derivatives(model)) {
    t.grad_phi = product->gradient;
    t.hess_phi = product->hessian;
    t.hess_phi_pattern = std::move(product->hessian_pattern);
  }
  // Otherwise entry by entry. Only the coordinates an entry contains can give a nonzero derivative: a
  // formation's ϕs couples each robot to its graph neighbours, so this is linear in the robots, not quadratic.
  for (unsigned i = 0; i < ns && !t.hess_phi_pattern; ++i) {
    if (c.phi_s.has(q[i])) t.grad_phi(i, 0) = simplify(c.phi_s.diff(as_symbol(q[i])));
    for (unsigned j = 0; j < ns; ++j)
      if (t.grad_phi(i, 0).has(q[j])) t.hess_phi(i, j) = simplify(t.grad_phi(i, 0).diff(as_symbol(q[j])));
  }
  t.ro = matrix(nr, 1), t.dro = matrix(nr, 1), t.ddro = matrix(nr, 1);
  for (unsigned i = 0; i < nr; ++i) {
    const ex ro = c.pbvc_profile.empty() ? c.pbvc.target.at(ns + i) : c.pbvc_profile[i];
    t.ro(i, 0) = ro;
    t.dro(i, 0) = simplify(ro.diff(model.time));
    t.ddro(i, 0) = simplify(ro.diff(model.time, 2));
  }
  for (const auto& element : c.pbsc_switching) {
    matrix r(nr, 1);
    for (unsigned i = 0; i < nr; ++i) r(i, 0) = element[i];
    t.switching.push_back(r);
  }
  t.target_pbvc = matrix(n, 1), t.target_pbsc = matrix(n, 1);
  for (unsigned i = 0; i < n; ++i) {
    t.target_pbvc(i, 0) = c.pbvc.target.at(i);
    t.target_pbsc(i, 0) = c.pbsc.target.at(i);
  }
  t.bs = diagonal_gain(model, "bs", d.Ds.cols(), errors);
  t.kp = diagonal_gain(model, "kp", nr, errors);
  // A free shape coordinate has no target: only its damping kd acts on it.
  for (unsigned i = 0; i < nr && i < model.control.r_free.size(); ++i)
    if (model.control.r_free[i]) t.kp[i] = 0;
  t.kd = diagonal_gain(model, "kd", nr, errors);
  for (auto [goal, out, controller] : {std::tuple{&c.pbvc, &t.pbvc_gains, "pbvc"}, {&c.pbsc, &t.pbsc_gains, "pbsc"}}) {
    out->bs = own_gain(*goal, "bs", t.bs, controller, errors);
    out->kp = own_gain(*goal, "kp", t.kp, controller, errors);
    out->kd = own_gain(*goal, "kd", t.kd, controller, errors);
    for (unsigned i = 0; i < nr && i < model.control.r_free.size() && i < out->kp.size(); ++i)
      if (model.control.r_free[i]) out->kp[i] = 0;
  }
  // Which shape coordinates are angles: M, τ and As depend on them through sin and cos only. Only
  // the nonzero entries can depend on anything, so they are listed once (a formation's M and As
  // have a few per robot; the dense loops were cubic in the robots).
  // The initial velocity must be admissible: q̇0 ∈ D(q0) = span S(q0) (eq. 6), at default parameters.
  {
    GiNaC::exmap at = model.parameter_values();
    for (unsigned i = 0; i < n; ++i) at[q[i]] = model.simulation.q0[i];
    try {
      const Eigen::MatrixXd S = evaluate(d.S, at);
      Eigen::VectorXd dq0(n);
      for (unsigned i = 0; i < n; ++i) dq0(i) = evaluate(model.simulation.dq0[i], at);
      const Eigen::VectorXd v = S.colPivHouseholderQr().solve(dq0);
      if ((S * v - dq0).norm() > 1e-9 * (1.0 + dq0.norm()))
        errors.emplace_back(
            model.simulation.where.line ? model.simulation.where : spec_start,
            "simulation.dq0 violates the constraint: the initial velocity is not in D(q0) = span S(q0)");
    } catch (const std::runtime_error& e) {
      errors.emplace_back(model.simulation.where.line ? model.simulation.where : spec_start,
                          std::string("simulation: the initial state does not evaluate: ") + e.what());
    }
  }
  t.pbvc_stop = c.pbvc.stop, t.pbsc_stop = c.pbsc.stop;
  t.pbsc_thresholds = c.pbsc_thresholds;
  if (!errors.empty()) throw SpecErrors(errors);
  return t;
}

}  // namespace pcdgen
