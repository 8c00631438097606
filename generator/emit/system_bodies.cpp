#include "emit/system_bodies.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "emit/allocation.hpp"
#include "emit/mangle.hpp"
#include "emit/traction_terms.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;

// Entry (i) of a vector or (i, j) of a matrix `array` (a name, or one of several matrices dQ[k]).
Indexed at(const Indexed& array, const Index& index, char open = '(') {
  Indexed out = array;
  out.open = open;
  for (const long i : index) out.index.push_back({i, 0, "", "", 0});
  return out;
}

// The nonzero entries of m into `array`; the array is zeroed first (`zero_first`) only when some
// entry is zero (every other one is assigned).
void assign_matrix(FunctionBody& body, const Indexed& array, const matrix& m, bool zero_first = true) {
  bool some_zero = false;
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j) {
      if (m(i, j).is_zero()) {
        some_zero = true;
        continue;
      }
      body.outputs.push_back({m.cols() == 1 ? at(array, {i}) : at(array, {i, j}), m(i, j)});
    }
  if (zero_first && some_zero) body.zero_first.push_back(array);
}
void assign_matrix(FunctionBody& body, const std::string& array, const matrix& m, bool zero_first = true) {
  assign_matrix(body, whole(array), m, zero_first);
}

// A PatternMatrix output: array.values[k] = m(pattern[k]), with `to` substituted when given.
// Every value is written, so the array needs no zeroing.
void assign_pattern(FunctionBody& body, const std::string& array, const matrix& m, const Pattern& pattern,
                    const GiNaC::exmap* to = nullptr) {
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    const ex e = m(pattern[k].first, pattern[k].second);
    body.outputs.push_back({entry(array + ".values", {static_cast<long>(k)}, '['), to ? e.subs(*to) : e});
  }
}

// A body evaluated at a state (q, v): v bound to the locals v0, v1, ..., q̇ = S v (eq. 6), and the
// substitution of that q̇ for the velocity symbols, so the dynamic terms are written at it.
struct StateBody {
  FunctionBody b;
  std::vector<GiNaC::symbol> v;
  matrix dq;
  GiNaC::exmap at_dq;
};

StateBody state_body(const SystemNames& names, const Model& model, const Decomposition& d,
                     const StoredPatterns& patterns) {
  StateBody s{names.body(false), {}, matrix(model.n(), 1), {}};
  for (unsigned j = 0; j < d.S.cols(); ++j) {
    s.v.emplace_back(admissible_velocity_local(j));
    s.b.inputs.push_back({s.v.back(), admissible_velocity_local(j), entry("v", {j})});
  }
  for (const auto& [i, j] : patterns["S"]) s.dq(i, 0) += d.S(i, j) * s.v[j];
  for (unsigned i = 0; i < model.n(); ++i) {
    const NamedSymbol& velocity = i < model.ns() ? model.ds[i] : model.dr[i - model.ns()];
    s.at_dq[velocity.symbol] = s.dq(i, 0);
  }
  return s;
}

// Sᵀ(τ0 − ∂V/∂q): the known part of the projected forces of eq. (12).
matrix projected_known_forces(const Decomposition& d, const ControlTerms& c, const StoredPatterns& patterns) {
  matrix f0(d.S.cols(), 1);
  for (const auto& [i, j] : patterns["S"]) f0(j, 0) += d.S(i, j) * (c.tau0(i, 0) - c.grad_V(i, 0));
  return f0;
}

// The projected forces Sᵀτ = (SᵀB) u + Sᵀ(τ0 − ∂V/∂q) of eq. (12) for the inputs u, bound in b as
// u0, u1, ...: one expression per admissible velocity.
matrix projected_forces(FunctionBody& b, const Decomposition& d, const ControlTerms& c,
                        const StoredPatterns& patterns) {
  std::vector<GiNaC::symbol> u;
  for (unsigned k = 0; k < c.StB.cols(); ++k) {
    u.emplace_back(input_local(k));
    b.inputs.push_back({u.back(), input_local(k), entry("u", {k})});
  }
  matrix f = projected_known_forces(d, c, patterns);
  for (const auto& [j, k] : patterns["StB"]) f(j, 0) += c.StB(j, k) * u[k];
  // u0/rw + u1/rw → (u0 + u1)/rw: one division per force, not one per input.
  for (unsigned j = 0; j < f.rows(); ++j) f(j, 0) = GiNaC::collect_common_factors(f(j, 0));
  return f;
}

constexpr std::array<const char*, 6> dynamic_term_names{"Hs", "Qs", "Hr", "Qr", "Qsr", "Qrs"};

// Everything the control step needs at one state (q, v) as one body, so that the common
// subexpressions of all of it, above all each angle's sin and cos, are evaluated once:
// Kinematics, q̇ = S v (eq. 6), the DynamicTerms at that q̇ (q̇ substituted symbolically), B, τ0,
// ∂V/∂q, SᵀB and Sᵀ(τ0 − ∂V/∂q).
FunctionBody state_terms_body(const SystemNames& names, const Model& model, const Decomposition& d,
                              const ControlTerms& c, const StoredPatterns& patterns) {
  StateBody s = state_body(names, model, d, patterns);
  // A stored matrix by its pattern; the dynamic terms with q̇ = S v substituted.
  const auto stored = [&](const std::string& target, const std::string& name, bool at_S_v = false) {
    assign_pattern(s.b, target, patterns.matrix_named(name), patterns[name], at_S_v ? &s.at_dq : nullptr);
  };
  stored("k.Ds", "Ds");
  stored("k.beta", "beta");
  stored("k.S", "S");
  assign_matrix(s.b, "dq", s.dq);
  for (const char* term : dynamic_term_names) stored(std::string("d.") + term, term, true);
  stored("B", "B");
  assign_matrix(s.b, "tau0", c.tau0);
  assign_matrix(s.b, "dV", c.grad_V);
  // The projected forces of eq. (12), Sᵀτ = (SᵀB) u + Sᵀ(τ0 − ∂V/∂q): what eqs. (9)-(10) and the
  // allocation use, without forming τ in R^n.
  stored("StB", "StB");
  assign_matrix(s.b, "f0", projected_known_forces(d, c, patterns));
  names.use_given_trig(s.b);
  return s.b;
}

// What one RK4 stage needs at (q, v) under inputs u held over the step: q̇ = S v, the DynamicTerms
// at it and the projected forces Sᵀτ = (SᵀB) u + Sᵀ(τ0 − ∂V/∂q) of eq. (12) as one expression per
// admissible velocity. Neither the kinematics nor SᵀB are stored: no stage reads them.
FunctionBody stage_terms_body(const SystemNames& names, const Model& model, const Decomposition& d,
                              const ControlTerms& c, const StoredPatterns& patterns) {
  StateBody s = state_body(names, model, d, patterns);
  assign_matrix(s.b, "dq", s.dq);
  for (const char* term : dynamic_term_names)
    assign_pattern(s.b, std::string("d.") + term, patterns.matrix_named(term), patterns[term], &s.at_dq);
  assign_matrix(s.b, "f", projected_forces(s.b, d, c, patterns));
  names.use_given_trig(s.b);
  return s.b;
}

// The pivot H_ii of diag(Hs, Hr), i < nu for Hs.
ex diagonal_pivot(const Decomposition& d, unsigned i) {
  const unsigned nu = d.Hs.rows();
  return i < nu ? d.Hs(i, i) : d.Hr(i - nu, i - nu);
}

// Whether e depends on the parameters alone: no coordinate, velocity or time in it. A formation's
// m and Ic + m d² are; the pivots of a robot whose inertia varies with r are not.
bool of_parameters_alone(const ex& e, const Model& model) {
  for (const auto* symbols : {&model.s, &model.r, &model.ds, &model.dr})
    for (const NamedSymbol& x : *symbols)
      if (e.has(x.symbol)) return false;
  return !e.has(model.time);
}

// Hs, Hr diagonal (known at generation) and the body has v̇ itself: with q̇ = S v substituted,
// v̇_i = (Sᵀτ − Q v)_i / H_ii, eqs. (9)-(10), the pivots H_ii out for the runtime's singularity
// test. `projected`: Sᵀτ = [us; ur] as given (eq. 12 driven directly), otherwise the forces of the
// inputs u and the known ones, Sᵀ(B u + τ0 − ∂V/∂q). One pass, nothing stored between the dynamic
// terms and the accelerations: what the hand-written form does. A pivot of the parameters alone
// is neither computed nor divided by here: v̇_i = (Sᵀτ − Q v)_i · c.inverse_pivot(i), which
// parameter_terms() computes, and tests, once for each P (parameter_terms_body).
FunctionBody diagonal_dynamics_body(const SystemNames& names, const Model& model, const Decomposition& d,
                                    const ControlTerms& c, const StoredPatterns& patterns, bool projected) {
  StateBody s = state_body(names, model, d, patterns);
  assign_matrix(s.b, "dq", s.dq);
  const unsigned nu = d.Hs.rows(), nv = d.S.cols();
  matrix Qv(nv, 1);  // [Qs Qsr; Qrs Qr] v by the blocks' patterns
  const auto add_block = [&](const char* name, unsigned row0, unsigned col0) {
    const matrix& Q = patterns.matrix_named(name);
    for (const auto& [i, j] : patterns[name]) Qv(row0 + i, 0) += Q(i, j) * s.v[col0 + j];
  };
  add_block("Qs", 0, 0);
  add_block("Qsr", 0, nu);
  add_block("Qrs", nu, 0);
  add_block("Qr", nu, nu);
  matrix f(nv, 1);
  if (projected) {
    for (unsigned i = 0; i < nv; ++i) {
      const GiNaC::symbol g(projected_force_local(i));
      s.b.inputs.push_back({g, projected_force_local(i), i < nu ? entry("us", {i}) : entry("ur", {i - nu})});
      f(i, 0) = g;
    }
  } else {
    f = projected_forces(s.b, d, c, patterns);
  }
  matrix spivot(nu, 1), rpivot(nv - nu, 1), dv(nv, 1);
  for (unsigned i = 0; i < nv; ++i) {
    const ex pivot = diagonal_pivot(d, i);
    const ex force = f(i, 0) - Qv(i, 0).subs(s.at_dq);
    if (of_parameters_alone(pivot, model)) {
      const GiNaC::symbol h(inverse_pivot_local(i));
      s.b.inputs.push_back({h, inverse_pivot_local(i), entry("c.inverse_pivot", {i})});
      dv(i, 0) = force * h;
      continue;
    }
    (i < nu ? spivot(i, 0) : rpivot(i - nu, 0)) = pivot;
    dv(i, 0) = force / pivot;
  }
  assign_matrix(s.b, "spivot", spivot, false);
  assign_matrix(s.b, "rpivot", rpivot, false);
  assign_matrix(s.b, "dv", dv);
  // The status checks as each value is written: no pass over the outputs afterwards.
  s.b.observers = {{"dq", "check.dq"}, {"dv", "check.dv"}, {"spivot", "check.pivot_s"}, {"rpivot", "check.pivot_r"}};
  s.b.observed_only = {"spivot", "rpivot"};  // the pivots go to the checks, not to a local
  names.use_given_trig(s.b);
  return s.b;
}

// ParameterTerms of the diagonal body above: 1/H_ii for each pivot of the parameters alone (zero
// for the others, which diagonal_dynamics() divides by itself), with those pivots' singularity
// checks, made once for each P instead of at every evaluation. Empty when no body uses them.
FunctionBody parameter_terms_body(const SystemNames& names, const Model& model, const Decomposition& d, bool fused) {
  FunctionBody b = names.body(false);
  const unsigned nu = d.Hs.rows(), nv = d.S.cols();
  matrix inverse(nv, 1), spivot(nu, 1), rpivot(nv - nu, 1);
  for (unsigned i = 0; fused && i < nv; ++i) {
    const ex pivot = diagonal_pivot(d, i);
    if (!of_parameters_alone(pivot, model)) continue;
    (i < nu ? spivot(i, 0) : rpivot(i - nu, 0)) = pivot;
    inverse(i, 0) = 1 / pivot;
  }
  assign_matrix(b, "c.inverse_pivot", inverse);
  assign_matrix(b, "spivot", spivot, false);
  assign_matrix(b, "rpivot", rpivot, false);
  b.observers = {{"spivot", "check.pivot_s"}, {"rpivot", "check.pivot_r"}};
  b.observed_only = {"spivot", "rpivot"};
  return b;
}

// How many pivots of the diagonal body are of the parameters alone (inverted by parameter_terms()).
unsigned constant_pivot_count(const Model& model, const Decomposition& d, bool fused) {
  unsigned count = 0;
  for (unsigned i = 0; fused && i < d.S.cols(); ++i) count += of_parameters_alone(diagonal_pivot(d, i), model);
  return count;
}

// The allocation (eq. 12) into `b`: SᵀB's blocks solved symbolically where they are square and
// solvable, else zeros the runtime's factorisation overwrites. Returns the block count.
std::size_t add_allocation(FunctionBody& b, const ControlTerms& c, const EmitChoices& choices, bool& by_blocks) {
  AllocationBlocks blocks = allocation_blocks(c.StB);
  if (choices.factorised_allocation) blocks.solvable = false;
  by_blocks = blocks.solvable;
  if (!blocks.solvable) {
    b.zero_first = {whole("u"), whole("det"), whole("bound")};  // the runtime factorises SᵀB instead
    return 1;
  }
  add_allocation_outputs(b, c.StB, blocks);
  // An input no block solves for (a column of SᵀB that is zero) stays zero.
  const auto solved = std::count_if(b.outputs.begin(), b.outputs.end(),
                                    [](const OutputAssignment& o) { return o.target && o.target->base == "u"; });
  if (solved < static_cast<long>(c.StB.cols())) b.zero_first.push_back(whole("u"));
  return blocks.rows.size();
}

// Sec. IV-D: ∂Qsr/∂θk at q̇ = S v, where the structure is proved.
std::optional<FunctionBody> qsr_parameter_derivatives_body(const SystemNames& names, const Model& model,
                                                           const Decomposition& d, const UncertaintyStructure& u,
                                                           const StoredPatterns& patterns) {
  if (!u.available()) return std::nullopt;
  StateBody s = state_body(names, model, d, patterns);
  for (std::size_t k = 0; k < u.dQsr.size(); ++k) {
    matrix at_dq(u.dQsr[k].rows(), u.dQsr[k].cols());
    for (unsigned i = 0; i < at_dq.rows(); ++i)
      for (unsigned j = 0; j < at_dq.cols(); ++j) at_dq(i, j) = u.dQsr[k](i, j).subs(s.at_dq);
    assign_matrix(s.b, Indexed{"dQ", static_cast<long>(k), '(', {}}, at_dq);
  }
  return s.b;
}

// The traction block's contact forces |F|² and N from λ (emit/traction_terms.hpp), at (q, v, v̇, u).
std::optional<TractionBodies> traction_bodies(const SystemNames& names, const Model& model, const Decomposition& d,
                                              const ControlTerms& c, const StoredPatterns& patterns) {
  if (model.traction.contacts.empty()) return std::nullopt;
  StateBody s = state_body(names, model, d, patterns);
  std::vector<GiNaC::symbol> dv;
  for (unsigned j = 0; j < d.S.cols(); ++j) {
    dv.emplace_back(acceleration_local(j));
    s.b.inputs.push_back({dv.back(), acceleration_local(j), entry("dv", {j})});
  }
  for (unsigned k = 0; k < model.inputs.size(); ++k)
    s.b.inputs.push_back({model.inputs[k].symbol, input_local(k), entry("u", {k})});
  const TractionTerms t = traction_terms(model, d, c, s.v, dv, s.at_dq, s.dq);
  TractionBodies out;
  assign_matrix(s.b, "force2", t.force2);
  out.force2 = std::move(s.b);
  StateBody at_state = state_body(names, model, d, patterns);
  assign_matrix(at_state.b, "normal", t.normal);
  out.normal = std::move(at_state.b);
  // N of the parameters alone: no coordinate and no velocity in any contact's expression.
  out.normal_fixed = true;
  for (unsigned k = 0; k < t.normal.rows(); ++k) {
    for (const ex& coordinate : model.q()) out.normal_fixed = out.normal_fixed && !t.normal(k, 0).has(coordinate);
    for (const GiNaC::symbol& velocity : s.v) out.normal_fixed = out.normal_fixed && !t.normal(k, 0).has(velocity);
  }
  return out;
}

}  // namespace

SystemBodies system_bodies(const Model& model, const Decomposition& d, const ControllerPlan& plan,
                           const SystemNames& names, const StoredPatterns& patterns, const EmitChoices& choices) {
  const ControlTerms& c = plan.terms();
  SystemBodies out;
  using Outputs = std::vector<std::pair<std::string, const matrix*>>;
  const auto dense = [&](bool velocities, const Outputs& outputs) {
    FunctionBody b = names.body(velocities);
    for (const auto& [array, m] : outputs) assign_matrix(b, array, *m);
    return b;
  };
  // Outputs (array, stored matrix name) written by their patterns.
  using PatternOutputs = std::vector<std::pair<std::string, std::string>>;
  const auto stored = [&](bool velocities, const PatternOutputs& outputs) {
    FunctionBody b = names.body(velocities);
    for (const auto& [array, name] : outputs) assign_pattern(b, array, patterns.matrix_named(name), patterns[name]);
    return b;
  };
  out.inertia = dense(false, {{"M", &model.M}});
  out.coriolis = dense(true, {{"C", &d.C}});
  out.constraint = stored(false, {{"A_s", "As"}});
  out.kinematics = stored(false, {{"k.Ds", "Ds"}, {"k.beta", "beta"}, {"k.S", "S"}});
  out.dynamic_terms = stored(
      true, {{"d.Hs", "Hs"}, {"d.Qs", "Qs"}, {"d.Hr", "Hr"}, {"d.Qr", "Qr"}, {"d.Qsr", "Qsr"}, {"d.Qrs", "Qrs"}});
  out.actuation = stored(false, {{"B", "B"}});
  assign_matrix(out.actuation, "tau0", c.tau0);
  out.state_terms = state_terms_body(names, model, d, c, patterns);
  // Fused when Hs and Hr are diagonal with no structurally zero pivot (the runtime's solve_spd
  // reports that one singular).
  bool zero_pivot = false;
  for (unsigned i = 0; i < d.Hs.rows(); ++i) zero_pivot = zero_pivot || is_zero_exactly(d.Hs(i, i));
  for (unsigned i = 0; i < d.Hr.rows(); ++i) zero_pivot = zero_pivot || is_zero_exactly(d.Hr(i, i));
  out.diagonal_inertia = is_diagonal(d.Hs) && is_diagonal(d.Hr) && !zero_pivot && !choices.solved_dynamics;
  if (out.diagonal_inertia) {
    out.diagonal_dynamics = diagonal_dynamics_body(names, model, d, c, patterns, false);
    out.projected_diagonal_dynamics = diagonal_dynamics_body(names, model, d, c, patterns, true);
  } else {
    out.stage_terms = stage_terms_body(names, model, d, c, patterns);
  }
  out.parameter_terms = parameter_terms_body(names, model, d, out.diagonal_inertia);
  out.constant_pivots = constant_pivot_count(model, d, out.diagonal_inertia);
  out.potential_gradient = dense(false, {{"dV", &c.grad_V}});
  out.allocation = names.body(false);
  out.allocation_block_count = add_allocation(out.allocation, c, choices, out.allocation_by_blocks);
  // ϕs, ∂ϕs/∂s and ∂²ϕs/∂s²: a formation's over its graph's edges (emit/edge_loop.hpp).
  EdgeOutputs value, gradient, derivatives;
  value.value = true;
  for (const auto& s_i : model.s) gradient.s.push_back(s_i.symbol);
  gradient.gradient = c.grad_phi;
  derivatives = gradient;
  derivatives.hessian = c.hess_phi;
  derivatives.hessian_pattern = patterns["hess_phi"];
  out.phi_s = {names.body(false), c.phi_s, value};
  out.phi_s.body.outputs.push_back({std::nullopt, c.phi_s});
  out.phi_s_gradient = {dense(false, {{"grad", &c.grad_phi}}), c.phi_s, gradient};
  out.phi_s_derivatives = {names.body(false), c.phi_s, derivatives};
  assign_pattern(out.phi_s_derivatives.body, "hess", c.hess_phi, patterns["hess_phi"]);
  assign_matrix(out.phi_s_derivatives.body, "grad", c.grad_phi);
  out.profile = dense(false, {{"ro", &c.ro}, {"dro", &c.dro}, {"ddro", &c.ddro}});
  out.targets = dense(false, {{"pbvc", &c.target_pbvc}, {"pbsc", &c.target_pbsc}});
  const unsigned n = model.n();
  matrix q0(n, 1), dq0(n, 1);
  for (unsigned i = 0; i < n; ++i) q0(i, 0) = model.simulation.q0[i], dq0(i, 0) = model.simulation.dq0[i];
  out.initial_state = dense(false, {{"q0", &q0}, {"dq0", &dq0}});
  for (const matrix& r : c.switching) {
    FunctionBody b = names.body(false);
    b.indent = "        ";
    for (unsigned i = 0; i < model.nr(); ++i)
      if (!r(i, 0).is_zero()) b.outputs.push_back({entry("r", {i}), r(i, 0)});
    out.switching_cases.push_back(std::move(b));
  }
  out.qsr_parameter_derivatives = qsr_parameter_derivatives_body(names, model, d, plan.uncertainty(), patterns);
  out.traction = traction_bodies(names, model, d, c, patterns);
  return out;
}

}  // namespace pcdgen
