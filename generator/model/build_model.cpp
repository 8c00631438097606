#include "model/build_model.hpp"

#include <fmt/format.h>

#include <map>
#include <new>
#include <set>

#include "spec/limits.hpp"

#include "symbolic/expression_parser.hpp"
#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

// Symbols of one agent (or of the single system): coordinates, velocities, parameters, inputs.
struct AgentSymbols {
  std::vector<NamedSymbol> s, r, ds, dr, inputs;
  std::vector<ParameterSymbol> parameters;
};

class Builder {
 public:
  explicit Builder(const Spec& spec) : spec_(spec) {}

  Model build() {
    try {
      return build_checked();
    } catch (const SpecErrors&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      // Not expected (each expression's own failures are located below), but never exit 3 for a spec.
      throw SpecErrors({SpecError({spec_.file, 1, 1}, "the model cannot be built: " + undefined_reason(e))});
    }
  }

 private:
  // GiNaC's and CLN's messages ("power::eval(): division by zero") in the spec's terms.
  static std::string undefined_reason(const std::exception& e) {
    const std::string what = e.what();
    if (what.find("division by zero") != std::string::npos) return "division by zero";
    return what;
  }

  // Runs the work on one spec expression: a GiNaC/CLN exception that only arises once it is
  // expanded, simplified or evaluated (1/(sin(x)^2 + cos(x)^2 - 1), 1/(m - 2) at m = 2) becomes a
  // located error at that expression instead of an internal one.
  template <class F>
  bool guarded(const SourceLocation& where, F&& work) {
    try {
      work();
      return true;
    } catch (const SpecError& e) {
      errors_.push_back(e);
    } catch (const SpecErrors&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      error(where, "the expression is undefined (" + undefined_reason(e) + " after simplification)");
    }
    return false;
  }

  // The expression has a value: its exact normal form exists and so does its value at the
  // parameters' spec values.
  // (Parameters of the agent template before stacking, the model's parameters and gains after.)
  void check_defined(const ex& e, const SourceLocation& where, bool stacked = false) {
    guarded(where, [&] { (void)simplify(e); });
    try {
      (void)e.subs(stacked ? model_.parameter_values() : template_parameter_values()).evalf();
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& x) {
      error(where, "the expression is undefined at the parameters' values (" + undefined_reason(x) + ")");
    }
  }

  GiNaC::exmap template_parameter_values() const {
    GiNaC::exmap values;
    for (const auto& p : t_.parameters) values[p.name.symbol] = GiNaC::numeric(p.value);
    return values;
  }

  void check_size() {
    const long per_agent = static_cast<long>(spec_.s.size() + spec_.r.size());
    const long total = per_agent * std::max(1, spec_.agents.count);
    if (total > spec_limits().coordinates)
      error(spec_.agents.count > 0 ? spec_.agents.where : spec_.s.front().where,
            fmt::format("the system has {} coordinates, beyond the limit {}", total, limit_hint("coordinates")));
  }

  Model build_checked() {
    check_names();
    check_size();
    if (!errors_.empty()) throw SpecErrors(errors_);
    make_template_symbols();
    const SymbolTable table = template_table(false);
    template_M_ = inertia_matrix(table);
    check_inertia_depends_only_on_r();
    template_V_ = potential_energy(table);
    template_A_ = constraint_rows(table);
    template_tau_ = generalized_forces(template_table(true));
    if (!errors_.empty()) throw SpecErrors(errors_);
    stack_agents();
    read_gains();
    check_global_names();
    read_actuators();
    read_bounds();
    read_control();
    read_simulation();
    read_design();
    if (!errors_.empty()) throw SpecErrors(errors_);
    return std::move(model_);
  }

  void error(const SourceLocation& where, const std::string& message) { errors_.emplace_back(where, message); }

  // Every declared name is unique across parameters, coordinates, inputs and gains, and no
  // velocity name d<coordinate> collides with a declared name.
  void check_names() {
    std::map<std::string, SourceLocation> seen;
    auto declare = [&](const Name& n, const std::string& kind) {
      auto [it, fresh] = seen.emplace(n.text, n.where);
      if (!fresh) {
        bool both = false;
        for (const auto& a : spec_.s)
          for (const auto& b : spec_.r) both |= a.text == n.text && b.text == n.text;
        error(n.where, both ? fmt::format("'{}' is listed in both coordinates.s and coordinates.r", n.text)
                            : fmt::format("{} '{}' is declared twice (first at {})", kind, n.text, it->second.str()));
      }
    };
    for (const auto& p : spec_.parameters) declare(p.name, "parameter");
    for (const auto& c : spec_.s) declare(c, "coordinate");
    for (const auto& c : spec_.r) declare(c, "coordinate");
    for (const auto& u : spec_.actuation.inputs) declare(u, "input");
    for (const auto& g : spec_.control.gains) declare(g.name, "gain");
    for (const auto& [name, _] : spec_.control.gain_lists) declare({name, spec_.control.where}, "gain");
    auto velocity_clash = [&](const Name& c) {
      const std::string v = "d" + c.text;
      if (seen.count(v))
        error(seen[v], fmt::format("'{}' is the velocity name of coordinate '{}' (velocities are "
                                   "named d<coordinate>); rename one of them",
                                   v, c.text));
    };
    for (const auto& c : spec_.s) velocity_clash(c);
    for (const auto& c : spec_.r) velocity_clash(c);
    for (const auto& [name, where] : spec_.agents.parameter_where) {
      bool known = false;
      for (const auto& p : spec_.parameters) known |= p.name.text == name;
      if (!known) error(where, fmt::format("agents.parameters: '{}' is not a parameter", name));
    }
    if (spec_.agents.count == 0 && !spec_.agents.parameters.empty())
      error(spec_.agents.where, "agents.parameters needs agents.count");
    if (spec_.agents.count > 0) {
      // Indexed names (x1, m2, ...) must not collide with declared names either.
      for (const auto& [name, where] : seen)
        for (int k = 1; k <= spec_.agents.count; ++k)
          if (seen.count(name + std::to_string(k)))
            error(seen[name + std::to_string(k)],
                  fmt::format("'{}{}' collides with the name of agent {}'s '{}'", name, k, k, name));
    }
  }

  void make_template_symbols() {
    auto make = [](const Name& n) { return NamedSymbol{n.text, GiNaC::symbol(n.text), n.where}; };
    for (const auto& c : spec_.s) {
      t_.s.push_back(make(c));
      t_.ds.push_back(make({"d" + c.text, c.where}));
    }
    for (const auto& c : spec_.r) {
      t_.r.push_back(make(c));
      t_.dr.push_back(make({"d" + c.text, c.where}));
    }
    for (const auto& u : spec_.actuation.inputs) t_.inputs.push_back(make(u));
    for (const auto& p : spec_.parameters) t_.parameters.push_back({make(p.name), p.value, p.unit, p.description, 0});
  }

  std::function<std::string(const std::string&)> explainer(bool inputs_allowed) const {
    return [this, inputs_allowed](const std::string& name) -> std::string {
      for (const auto& u : spec_.actuation.inputs)
        if (u.text == name && !inputs_allowed) return "inputs may appear only in actuation.tau";
      for (const auto& g : spec_.control.gains)
        if (g.name.text == name) return "control gains may appear in the control block and bounds, not in the model";
      if (name.size() > 1 && name[0] == 'd') {
        std::string coords;
        for (const auto& c : spec_.s) coords += (coords.empty() ? "" : ", ") + c.text;
        for (const auto& c : spec_.r) coords += ", " + c.text;
        return fmt::format(
            "a velocity that matches no coordinate: there is no coordinate '{}'; "
            "velocities are named d<coordinate>, here d of: {}",
            name.substr(1), coords);
      }
      return "";
    };
  }

  SymbolTable template_table(bool with_inputs) const {
    SymbolTable table;
    for (const auto* group : {&t_.s, &t_.r, &t_.ds, &t_.dr})
      for (const auto& c : *group) table.symbols[c.name] = c.symbol;
    for (const auto& p : t_.parameters) table.symbols[p.name.name] = p.name.symbol;
    if (with_inputs)
      for (const auto& u : t_.inputs) table.symbols[u.name] = u.symbol;
    table.explain_unknown = explainer(with_inputs);
    return table;
  }

  std::vector<ex> template_velocities() const {
    std::vector<ex> v;
    for (const auto& c : t_.ds) v.push_back(c.symbol);
    for (const auto& c : t_.dr) v.push_back(c.symbol);
    return v;
  }

  std::string velocity_list(const ex& e) const {
    std::string out;
    for (const auto& v : template_velocities())
      if (e.has(v)) out += (out.empty() ? "" : ", ") + to_text(v);
    return out;
  }

  // M = ∂²T/∂q̇², term by term on the expanded kinetic energy (sparse: only the velocities a term
  // contains are differentiated), with the check that T is exactly a quadratic form.
  GiNaC::matrix inertia_matrix(const SymbolTable& table) {
    const unsigned n = static_cast<unsigned>(t_.s.size() + t_.r.size());
    GiNaC::matrix M(n, n);
    if (spec_.inertia_matrix) {
      const auto& rows = *spec_.inertia_matrix;
      if (rows.size() != n) {
        error(spec_.inertia_where, fmt::format("inertia_matrix has {} rows for {} coordinates", rows.size(), n));
        return M;
      }
      for (unsigned i = 0; i < n; ++i) {
        if (rows[i].size() != n) {
          error(rows[i].empty() ? spec_.inertia_where : rows[i][0].where,
                fmt::format("inertia_matrix row {} has {} entries for {} coordinates", i + 1, rows[i].size(), n));
          continue;
        }
        for (unsigned j = 0; j < n; ++j) {
          try {
            M(i, j) = parse_expression(rows[i][j], table);
          } catch (const SpecError& e) {
            errors_.push_back(e);
            continue;
          }
          if (!velocity_list(M(i, j)).empty())
            error(rows[i][j].where, fmt::format("inertia_matrix entry ({}, {}) depends on the velocities {}", i + 1,
                                                j + 1, velocity_list(M(i, j))));
        }
      }
      for (unsigned i = 0; i < n && errors_.empty(); ++i)
        for (unsigned j = 0; j < n && errors_.empty(); ++j) check_defined(M(i, j), rows[i][j].where);
      for (unsigned i = 0; i < n; ++i)
        for (unsigned j = i + 1; j < n && errors_.empty(); ++j)
          guarded(rows[i][j].where, [&] {
            if (!is_zero_exactly(M(i, j) - M(j, i)))
              error(rows[i][j].where, fmt::format("inertia_matrix is not symmetric: entry ({}, {}) = '{}' but "
                                                  "({}, {}) = '{}'",
                                                  i + 1, j + 1, to_text(M(i, j)), j + 1, i + 1, to_text(M(j, i))));
          });
      inertia_where_ = spec_.inertia_where;
      return M;
    }
    const ExprText& text = *spec_.kinetic_energy;
    inertia_where_ = text.where;
    ex T;
    try {
      T = parse_expression(text, table);
    } catch (const SpecError& e) {
      errors_.push_back(e);
      return M;
    }
    if (!guarded(text.where, [&] { kinetic_energy_terms(T, M, text); })) return GiNaC::matrix(n, n);
    check_defined(T, text.where);
    return M;
  }

  // The body of inertia_matrix() for a kinetic energy T (guarded: GiNaC may throw).
  void kinetic_energy_terms(const ex& T, GiNaC::matrix& M, const ExprText& text) {
    const unsigned n = M.rows();
    const auto vel = template_velocities();
    const ex expanded = T.expand();
    std::vector<ex> terms;
    if (GiNaC::is_a<GiNaC::add>(expanded))
      for (std::size_t i = 0; i < expanded.nops(); ++i) terms.push_back(expanded.op(i));
    else
      terms.push_back(expanded);
    for (const ex& term : terms) {
      std::vector<unsigned> in;
      for (unsigned k = 0; k < n; ++k)
        if (term.has(vel[k])) in.push_back(k);
      int degree = 0;
      bool polynomial = true;
      for (unsigned k : in) {
        polynomial &= term.is_polynomial(vel[k]);
        if (polynomial) degree += term.degree(vel[k]);
      }
      if (!polynomial || degree != 2) {
        const std::string why = !polynomial ? "is not polynomial in the velocities"
                                : degree == 0
                                    ? "does not involve the velocities (a potential belongs in potential_energy)"
                                    : fmt::format("has degree {} in the velocities", degree);
        error(text.where,
              fmt::format("kinetic energy is not quadratic in the velocities: the term '{}' {}", to_text(term), why));
        continue;
      }
      if (in.size() == 1) {
        M(in[0], in[0]) += term.diff(GiNaC::ex_to<GiNaC::symbol>(vel[in[0]]), 2);
      } else {
        const ex mixed =
            term.diff(GiNaC::ex_to<GiNaC::symbol>(vel[in[0]])).diff(GiNaC::ex_to<GiNaC::symbol>(vel[in[1]]));
        M(in[0], in[1]) += mixed;
        M(in[1], in[0]) += mixed;
      }
    }
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j) M(i, j) = simplify(M(i, j));
  }

  // Sec. II: M = M(r). Each entry that involves a constrained coordinate is named.
  void check_inertia_depends_only_on_r() {
    const unsigned n = template_M_.rows();
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = i; j < n; ++j)
        for (const auto& c : t_.s)
          if (template_M_(i, j).has(c.symbol)) {
            const std::string qi = i < t_.s.size() ? t_.s[i].name : t_.r[i - t_.s.size()].name;
            const std::string qj = j < t_.s.size() ? t_.s[j].name : t_.r[j - t_.s.size()].name;
            error(inertia_where_, fmt::format("M depends on the constrained coordinate {}: entry M[{},{}] = '{}'; the "
                                              "inertia must depend only on r (Sec. II)",
                                              c.name, qi, qj, to_text(template_M_(i, j))));
          }
  }

  ex potential_energy(const SymbolTable& table) {
    if (!spec_.potential_energy) return 0;
    try {
      const ex V = parse_expression(*spec_.potential_energy, table);
      check_defined(V, spec_.potential_energy->where);
      if (!velocity_list(V).empty())
        error(spec_.potential_energy->where,
              "potential_energy depends on the velocities " + velocity_list(V) + " (it is V(q))");
      return V;
    } catch (const SpecError& e) {
      errors_.push_back(e);
      return 0;
    }
  }

  // Each Pfaffian row a(q)·q̇ = 0: linear in q̇, and (Sec. II, eq. 3) acting only on ṡ with
  // coefficients that depend only on r.
  GiNaC::matrix constraint_rows(const SymbolTable& table) {
    const unsigned ns = static_cast<unsigned>(t_.s.size());
    GiNaC::matrix A(static_cast<unsigned>(spec_.constraints.size()), ns);
    for (unsigned i = 0; i < spec_.constraints.size(); ++i) {
      const ExprText& text = spec_.constraints[i];
      constraint_where_.push_back(text.where);
      guarded(text.where, [&] { constraint_row(i, text, table, A); });
    }
    return A;
  }

  // Row i of As from constraint i (guarded by the caller: GiNaC may throw).
  void constraint_row(unsigned i, const ExprText& text, const SymbolTable& table, GiNaC::matrix& A) {
    const unsigned ns = static_cast<unsigned>(t_.s.size()), n = ns + static_cast<unsigned>(t_.r.size());
    const auto vel = template_velocities();
    ex row;
    try {
      row = parse_expression(text, table);
    } catch (const SpecError& e) {
      errors_.push_back(e);
      return;
    }
    ex linear = 0;
    bool ok = true;
    std::vector<ex> coeff(n, 0);
    for (unsigned k = 0; k < n; ++k) {
      if (!row.has(vel[k])) continue;
      coeff[k] = row.diff(GiNaC::ex_to<GiNaC::symbol>(vel[k]));
      linear += coeff[k] * vel[k];
      if (!velocity_list(coeff[k]).empty()) ok = false;
    }
    if (!ok || !is_zero_exactly(row - linear)) {
      error(text.where, fmt::format("constraint {} is not linear in the velocities: '{}' (a Pfaffian row "
                                    "is a(q)·q̇ = 0)",
                                    i + 1, to_text(row)));
      return;
    }
    bool any = false;
    for (unsigned k = 0; k < n; ++k) any |= !coeff[k].is_zero();
    if (!any) {
      error(text.where, fmt::format("constraint {} involves no velocity", i + 1));
      return;
    }
    for (unsigned k = ns; k < n; ++k)
      if (!is_zero_exactly(coeff[k]))
        error(text.where, fmt::format("constraint {} involves the velocity {} of shape coordinate {}; "
                                      "the constraint must act only on s (eq. 3)",
                                      i + 1, t_.dr[k - ns].name, t_.r[k - ns].name));
    for (unsigned k = 0; k < ns; ++k) {
      for (const auto& c : t_.s)
        if (coeff[k].has(c.symbol))
          error(text.where, fmt::format("constraint {} depends on the constrained coordinate {} (its "
                                        "coefficient of {} is '{}'); it must depend only on r (eq. 3)",
                                        i + 1, c.name, t_.ds[k].name, to_text(coeff[k])));
      A(i, k) = simplify(coeff[k]);
    }
  }

  GiNaC::matrix generalized_forces(const SymbolTable& table) {
    const unsigned n = static_cast<unsigned>(t_.s.size() + t_.r.size());
    GiNaC::matrix tau(n, 1);
    const Actuation& act = spec_.actuation;
    std::vector<std::pair<unsigned, const ExprText*>> given;
    if (!act.tau.empty()) {
      if (act.tau.size() != n) {
        error(act.tau.front().where,
              fmt::format("actuation.tau has {} entries for {} coordinates (s then r)", act.tau.size(), n));
        return tau;
      }
      for (unsigned i = 0; i < n; ++i) given.emplace_back(i, &act.tau[i]);
    }
    for (const auto& [name, text] : act.tau_by_name) {
      unsigned index = n;
      for (unsigned i = 0; i < n; ++i)
        if ((i < t_.s.size() ? t_.s[i].name : t_.r[i - t_.s.size()].name) == name) index = i;
      if (index == n) {
        error(text.where, fmt::format("actuation.tau: '{}' is not a coordinate", name));
        continue;
      }
      given.emplace_back(index, &text);
    }
    for (const auto& [i, text] : given) {
      try {
        tau(i, 0) = parse_expression(*text, table);
      } catch (const SpecError& e) {
        errors_.push_back(e);
        continue;
      }
      check_defined(tau(i, 0), text->where);
      // τ = B(q)u + τ0(q): affine in the inputs jointly (u1*u2 is not).
      for (const auto& u : t_.inputs) {
        if (!tau(i, 0).has(u.symbol)) continue;
        const ex column =
            tau(i, 0).is_polynomial(u.symbol) ? tau(i, 0).diff(GiNaC::ex_to<GiNaC::symbol>(u.symbol)) : ex(u.symbol);
        for (const auto& v : t_.inputs)
          if (column.has(v.symbol)) {
            error(text->where, fmt::format("actuation.tau is not linear in the inputs ({} multiplies {}); it must be "
                                           "B(q)u + τ0(q)",
                                           u.name, v.name));
            break;
          }
      }
    }
    return tau;
  }

  // Agent k's copy of each template symbol (x -> x<k>), stacked as in Sec. V-C:
  // s = [s of agent 1; s of agent 2; ...], r = [r of agent 1; ...].
  void stack_agents() {
    model_.system = spec_.system.text;
    model_.file = spec_.file;
    model_.description = spec_.description;
    model_.inertia_where = inertia_where_;
    const int N = spec_.agents.count;
    model_.agent_count = N;
    if (N == 0) {
      model_.s = t_.s, model_.r = t_.r, model_.ds = t_.ds, model_.dr = t_.dr;
      model_.inputs = t_.inputs, model_.parameters = t_.parameters;
      model_.M = template_M_, model_.V = template_V_, model_.constraint_s = template_A_;
      model_.tau = template_tau_, model_.constraint_where = constraint_where_;
      return;
    }
    const unsigned ns = static_cast<unsigned>(t_.s.size()), nr = static_cast<unsigned>(t_.r.size());
    const unsigned nt = ns + nr, p = template_A_.rows();
    auto indexed = [](const NamedSymbol& c, int k) {
      const std::string name = c.name + std::to_string(k);
      return NamedSymbol{name, GiNaC::symbol(name), c.where};
    };
    std::vector<GiNaC::exmap> maps(N);
    for (const auto& par : t_.parameters)
      if (!spec_.agents.parameters.count(par.name.name)) model_.parameters.push_back(par);
    for (int k = 0; k < N; ++k) {
      auto copy = [&](const std::vector<NamedSymbol>& from, std::vector<NamedSymbol>& to) {
        for (const auto& c : from) {
          to.push_back(indexed(c, k + 1));
          maps[k][c.symbol] = to.back().symbol;
        }
      };
      copy(t_.s, model_.s);
      copy(t_.r, model_.r);
      copy(t_.ds, model_.ds);
      copy(t_.dr, model_.dr);
      copy(t_.inputs, model_.inputs);
      for (const auto& par : t_.parameters) {
        const auto per_agent = spec_.agents.parameters.find(par.name.name);
        if (per_agent == spec_.agents.parameters.end()) continue;
        ParameterSymbol copy_of = par;
        copy_of.name = indexed(par.name, k + 1);
        copy_of.value = per_agent->second[k];
        copy_of.agent = k + 1;
        maps[k][par.name.symbol] = copy_of.name.symbol;
        model_.parameters.push_back(copy_of);
      }
    }
    const unsigned n = nt * N;
    auto global = [&](unsigned i, int k) { return i < ns ? k * ns + i : N * ns + k * nr + (i - ns); };
    model_.M = GiNaC::matrix(n, n);
    model_.constraint_s = GiNaC::matrix(p * N, ns * N);
    model_.tau = GiNaC::matrix(n, 1);
    for (int k = 0; k < N; ++k) {
      for (unsigned i = 0; i < nt; ++i) {
        for (unsigned j = 0; j < nt; ++j)
          if (!template_M_(i, j).is_zero()) model_.M(global(i, k), global(j, k)) = template_M_(i, j).subs(maps[k]);
        model_.tau(global(i, k), 0) = template_tau_(i, 0).subs(maps[k]);
      }
      for (unsigned row = 0; row < p; ++row) {
        for (unsigned j = 0; j < ns; ++j)
          model_.constraint_s(k * p + row, k * ns + j) = template_A_(row, j).subs(maps[k]);
        model_.constraint_where.push_back(constraint_where_[row]);
      }
      model_.V += template_V_.subs(maps[k]);
    }
  }

  // A number-valued expression (numbers, pi, parameters and gains at their defaults).
  std::optional<double> constant(const ExprText& text, const SymbolTable& table) {
    try {
      const ex e = parse_expression(text, table).subs(model_.parameter_values()).evalf();
      if (!GiNaC::is_a<GiNaC::numeric>(e) || !GiNaC::ex_to<GiNaC::numeric>(e).is_real()) {
        error(text.where, "'" + text.text + "' must evaluate to a real number");
        return std::nullopt;
      }
      return GiNaC::ex_to<GiNaC::numeric>(e).to_double();
    } catch (const SpecError& e) {
      errors_.push_back(e);
      return std::nullopt;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      error(text.where, "'" + text.text + "' is undefined at the parameters' values (" + undefined_reason(e) + ")");
      return std::nullopt;
    }
  }

  // Indices of the (global) coordinates a spec key names: a global name, or (multi-agent) a
  // model name standing for that coordinate of every agent.
  std::vector<unsigned> coordinates_named(const std::string& key, bool shape_only) const {
    std::vector<unsigned> out;
    const unsigned n = model_.n();
    for (unsigned i = shape_only ? model_.ns() : 0; i < n; ++i) {
      const std::string& name = model_.coordinate_name(i);
      if (name == key) out.push_back(i);
    }
    if (!out.empty() || model_.agent_count == 0) return out;
    const unsigned ns = static_cast<unsigned>(t_.s.size()), nr = static_cast<unsigned>(t_.r.size());
    for (unsigned j = 0; j < ns && !shape_only; ++j)
      if (t_.s[j].name == key)
        for (int k = 0; k < model_.agent_count; ++k) out.push_back(k * ns + j);
    for (unsigned j = 0; j < nr; ++j)
      if (t_.r[j].name == key)
        for (int k = 0; k < model_.agent_count; ++k) out.push_back(model_.ns() + k * nr + j);
    return out;
  }

  void read_gains() {
    for (const auto& g : spec_.control.gains)
      model_.control.gains.push_back(
          {NamedSymbol{g.name.text, GiNaC::symbol(g.name.text), g.name.where}, g.value, "", "", 0});
  }

  // After stacking, every symbol name (x3, dx3, m3, u_left3, gains) is distinct.
  void check_global_names() {
    std::map<std::string, SourceLocation> seen;
    auto check = [&](const NamedSymbol& n) {
      auto [it, fresh] = seen.emplace(n.name, n.where);
      if (!fresh)
        error(n.where, fmt::format("the name '{}' arises twice once agents are indexed (also from {})", n.name,
                                   it->second.str()));
    };
    for (const auto* group : {&model_.s, &model_.r, &model_.ds, &model_.dr, &model_.inputs})
      for (const auto& c : *group) check(c);
    for (const auto& p : model_.parameters) check(p.name);
    for (const auto& g : model_.control.gains) check(g.name);
  }

  // actuation.actuators: a declared input name applies to that input of every agent, an indexed
  // one (u_right2) to one agent and replaces the declared entry there.
  void read_actuators() {
    const std::vector<ActuatorSpec>& given = spec_.actuation.actuators;
    model_.actuators.assign(model_.inputs.size(), ActuatorSetup{});
    auto setup = [](const ActuatorSpec& a) {
      ActuatorSetup out;
      out.torque_limit = a.torque_limit.value_or(ActuatorSetup::none);
      out.gear_ratio = a.gear_ratio.value_or(1.0);
      out.stall_torque = a.stall_torque.value_or(ActuatorSetup::none);
      out.no_load_speed = a.no_load_speed.value_or(ActuatorSetup::none);
      out.lag = a.lag.value_or(0.0);
      out.delay = a.delay.value_or(0);
      out.given = true;
      out.where = a.input.where;
      return out;
    };
    const std::size_t per_agent = t_.inputs.size();
    std::vector<bool> known(given.size(), false);
    // Declared names first (every agent), then model names (one input), so the latter win.
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t g = 0; g < given.size(); ++g) {
        const std::string& key = given[g].input.text;
        for (std::size_t i = 0; i < model_.inputs.size(); ++i) {
          const bool match =
              pass == 0 ? model_.agent_count > 0 && t_.inputs[i % per_agent].name == key : model_.inputs[i].name == key;
          if (match) model_.actuators[i] = setup(given[g]), known[g] = true;
        }
      }
    for (std::size_t g = 0; g < given.size(); ++g) {
      if (known[g]) continue;
      std::string list;
      for (const auto& u : t_.inputs) list += (list.empty() ? "" : ", ") + u.name;
      error(given[g].input.where, fmt::format("actuation.actuators: '{}' is not an input (inputs: {})",
                                              given[g].input.text, list.empty() ? "none" : list));
    }
  }

  void read_bounds() {
    const unsigned nr = model_.nr();
    model_.r_bounds.assign(nr, {-3.141592653589793, 3.141592653589793});
    model_.r_bounded.assign(nr, false);
    SymbolTable numbers;
    numbers.symbols = constants_table().symbols;
    for (const auto& [key, bound] : spec_.bounds) {
      const auto idx = coordinates_named(key, true);
      if (idx.empty()) {
        error(bound.lower.where, fmt::format("bounds: '{}' is not a shape coordinate (bounds are given for r)", key));
        continue;
      }
      const auto lo = constant(bound.lower, numbers), hi = constant(bound.upper, numbers);
      if (!lo || !hi) continue;
      if (!(*lo < *hi)) {
        error(bound.lower.where, fmt::format("bounds.{}: lower bound {} is not below upper bound {}", key, *lo, *hi));
        continue;
      }
      for (unsigned i : idx) {
        model_.r_bounds[i - model_.ns()] = {*lo, *hi};
        model_.r_bounded[i - model_.ns()] = true;
      }
    }
  }

  // Parameters and gains only: for targets, bounds, gains and offsets.
  SymbolTable constants_table() const {
    SymbolTable table;
    for (const auto& p : model_.parameters) table.symbols[p.name.name] = p.name.symbol;
    for (const auto& g : model_.control.gains) table.symbols[g.name.name] = g.name.symbol;
    return table;
  }

  SymbolTable global_table(bool coordinates, bool with_time) const {
    SymbolTable table = constants_table();
    if (coordinates) {
      for (const auto* group : {&model_.s, &model_.r, &model_.ds, &model_.dr})
        for (const auto& c : *group) table.symbols[c.name] = c.symbol;
    }
    if (with_time) table.symbols["t"] = model_.time;
    return table;
  }

  // name -> value(s) for coordinates, expanded to one expression per coordinate.
  std::vector<ex> coordinate_values(const std::map<std::string, AgentValues>& given, const std::string& what,
                                    const std::vector<ex>& defaults, std::vector<bool>* given_mask, bool shape_only) {
    std::vector<ex> out = defaults;
    const SymbolTable table = constants_table();
    for (const auto& [key, values] : given) {
      const auto idx = coordinates_named(key, shape_only);
      if (idx.empty()) {
        error(values.where, fmt::format("{}: '{}' is not a {}coordinate", what, key, shape_only ? "shape " : ""));
        continue;
      }
      if (values.values.size() != 1 && values.values.size() != idx.size()) {
        error(values.where, fmt::format("{}.{}: give one value or one per agent ({}), not {}", what, key, idx.size(),
                                        values.values.size()));
        continue;
      }
      for (std::size_t j = 0; j < idx.size(); ++j) {
        const ExprText& text = values.values[values.values.size() == 1 ? 0 : j];
        try {
          out[idx[j] - (shape_only ? model_.ns() : 0)] = parse_expression(text, table);
          if (j == 0 || values.values.size() > 1)
            check_defined(out[idx[j] - (shape_only ? model_.ns() : 0)], text.where, true);
          if (given_mask) (*given_mask)[idx[j]] = true;
        } catch (const SpecError& e) {
          errors_.push_back(e);
        }
      }
    }
    return out;
  }

  void read_control() {
    const Control& c = spec_.control;
    ControlGoal& goal = model_.control;
    goal.present = c.present;
    goal.where = c.where;
    if (!c.present) return;
    goal.gain_lists = c.gain_lists;
    goal.pbsc_delta_m = c.pbsc.delta_m, goal.pbsc_eps_v = c.pbsc.eps_v, goal.pbsc_eps_r = c.pbsc.eps_r;
    goal.pbsc_separation = c.pbsc.separation;
    goal.pbsc_eps_dr = c.pbsc.eps_dr, goal.pbsc_settle = c.pbsc.settle;
    const unsigned n = model_.n(), ns = model_.ns();
    goal.target_given.assign(n, false);
    goal.target = coordinate_values(c.target, "control.target", std::vector<ex>(n, 0), &goal.target_given, false);
    auto overrides = [&](const std::vector<Parameter>& given, const char* what) {
      std::vector<std::pair<std::string, double>> out;
      for (const auto& g : given) {
        bool known = false;
        for (const auto& existing : goal.gains) known |= existing.name.name == g.name.text;
        if (!known || g.name.text == "bs" || g.name.text == "kp" || g.name.text == "kd")
          error(g.name.where,
                fmt::format("{}: '{}' must be a scalar gain of control.gains (not bs, kp or kd)", what, g.name.text));
        out.emplace_back(g.name.text, g.value);
      }
      return out;
    };
    goal.pbvc_gains = overrides(c.pbvc.gains, "control.pbvc.gains");
    goal.pbsc_gains = overrides(c.pbsc.gains, "control.pbsc.gains");
    goal.pbvc_given = goal.pbsc_given = goal.target_given;
    goal.pbvc_target = coordinate_values(c.pbvc.target, "control.pbvc.target", goal.target, &goal.pbvc_given, false);
    goal.pbsc_target = coordinate_values(c.pbsc.target, "control.pbsc.target", goal.target, &goal.pbsc_given, false);

    const SymbolTable table = global_table(true, false);
    if (c.potential) {
      try {
        goal.phi_s = parse_expression(*c.potential, table);
        check_defined(goal.phi_s, c.potential->where, true);
        goal.phi_s_origin = "expression";
        for (const auto* group : {&model_.r, &model_.ds, &model_.dr})
          for (const auto& sym : *group)
            if (goal.phi_s.has(sym.symbol))
              error(c.potential->where,
                    fmt::format("control.potential depends on {}; ϕs is a function of s only", sym.name));
      } catch (const SpecError& e) {
        errors_.push_back(e);
      }
    } else if (c.formation) {
      formation_potential(*c.formation);
    } else if (!c.target.empty()) {
      // The quadratic potential of Theorem 4's proof, with gain ks when the spec has one.
      ex gain = 1;
      for (const auto& g : goal.gains)
        if (g.name.name == "ks") gain = g.name.symbol;
      for (unsigned i = 0; i < ns; ++i) goal.phi_s += gain / 2 * GiNaC::pow(model_.s[i].symbol - goal.target[i], 2);
      goal.phi_s_origin = "quadratic default: ks/2 |s - s_d|^2";
    }

    std::vector<ex> r_target(goal.target.begin() + ns, goal.target.end());
    if (c.pbvc.present) {
      std::map<std::string, AgentValues> profile;
      for (const auto& [key, text] : c.pbvc.profile) profile[key] = AgentValues{{text}, text.where};
      goal.pbvc_profile = r_target;
      const SymbolTable timed = global_table(false, true);
      for (const auto& [key, text] : c.pbvc.profile) {
        const auto idx = coordinates_named(key, true);
        if (idx.empty()) {
          error(text.where, fmt::format("control.pbvc.profile: '{}' is not a shape coordinate", key));
          continue;
        }
        try {
          const ex e = parse_expression(text, timed);
          check_defined(e, text.where, true);
          for (unsigned i : idx) goal.pbvc_profile[i - ns] = e;
        } catch (const SpecError& e) {
          errors_.push_back(e);
        }
      }
      goal.pbvc_stop_kappa = c.pbvc.stop.kappa;
      goal.pbvc_stop_phi = c.pbvc.stop.phi;
    }
    if (c.pbsc.present) {
      for (const auto& element : c.pbsc.switching) {
        std::map<std::string, AgentValues> values;
        for (const auto& [key, text] : element) values[key] = AgentValues{{text}, text.where};
        goal.pbsc_switching.push_back(coordinate_values(values, "control.pbsc.switching", r_target, nullptr, true));
      }
      goal.pbsc_stop_kappa = c.pbsc.stop.kappa;
      goal.pbsc_stop_phi = c.pbsc.stop.phi;
    }
  }

  // design.vary names scalar gains that the PBVC profile uses; their spec value is the
  // hand-chosen design the result is compared with (the PBVC override if there is one).
  void read_design() {
    const DesignSpec& d = spec_.design;
    DesignSetup& out = model_.design;
    out.where = d.where;
    out.points = d.points.value_or(0);
    out.window = d.window.value_or(0.0);
    const ControlGoal& goal = model_.control;
    for (const auto& range : d.vary) {
      const ParameterSymbol* gain = nullptr;
      for (const auto& g : goal.gains)
        if (g.name.name == range.name.text) gain = &g;
      bool in_profile = false;
      for (const auto& e : goal.pbvc_profile) in_profile |= gain && e.has(gain->name.symbol);
      if (!in_profile) {
        std::string used;
        for (const auto& g : goal.gains) {
          bool uses = false;
          for (const auto& e : goal.pbvc_profile) uses |= e.has(g.name.symbol);
          if (uses) used += (used.empty() ? "" : ", ") + g.name.name;
        }
        error(range.name.where,
              fmt::format("design.vary: '{}' is not a gain of the PBVC profile ({})", range.name.text,
                          used.empty() ? "the profile uses no gains" : "gains in the profile: " + used));
        continue;
      }
      double value = gain->value;
      for (const auto& [name, v] : goal.pbvc_gains)
        if (name == range.name.text) value = v;
      out.vary.push_back({range.name.text, gain->name.symbol, range.lower, range.upper, value, range.name.where});
    }
  }

  void read_simulation() {
    const Simulation& sim = spec_.simulation;
    const unsigned n = model_.n();
    SimulationSetup& out = model_.simulation;
    out.where = sim.where;
    out.q0 = coordinate_values(sim.q0, "simulation.q0", std::vector<ex>(n, 0), nullptr, false);
    // dq0 is keyed by coordinate name too (the velocity of that coordinate).
    out.dq0 = coordinate_values(sim.dq0, "simulation.dq0", std::vector<ex>(n, 0), nullptr, false);
    auto positive = [&](const std::optional<double>& v, double fallback, const char* key) {
      if (!v) return fallback;
      if (!(*v > 0)) error(sim.where, fmt::format("simulation.{} must be positive", key));
      return *v;
    };
    out.t_final = positive(sim.t_final, 20.0, "t_final");
    out.dt = positive(sim.dt, 1e-3, "dt");
    out.control_rate = sim.control_rate ? positive(sim.control_rate, 0.0, "control_rate") : 0.0;
    out.realism = sim.realism.present;
    out.realism_values = sim.realism.values;
    if (out.control_rate > 0 && out.dt > 1.0 / out.control_rate + 1e-15)
      error(sim.where, "simulation.dt must not exceed the control period 1/control_rate");
  }

  // ϕs = k/2 (s - o)ᵀ (L ⊗ I)(s - o), eq. (36), written as k/2 Σ_edges |(p_i - o_i) - (p_j - o_j)|².
  void formation_potential(const Formation& f) {
    const int N = model_.agent_count;
    if (N < 2) {
      error(f.where, "a formation potential needs agents.count of at least 2");
      return;
    }
    std::vector<unsigned> position;
    for (const auto& name : f.position) {
      for (const auto& other : f.position)
        if (&other != &name && other.text == name.text) {
          error(name.where, fmt::format("formation position '{}' is listed twice", name.text));
          return;
        }
      unsigned j = 0;
      while (j < t_.s.size() && t_.s[j].name != name.text) ++j;
      if (j == t_.s.size()) {
        error(name.where,
              fmt::format("formation position '{}' is not a constrained coordinate of the agent model", name.text));
        return;
      }
      position.push_back(j);
    }
    if (static_cast<int>(f.offsets.size()) != N) {
      error(f.where, fmt::format("formation offsets: {} given for {} agents", f.offsets.size(), N));
      return;
    }
    std::vector<std::pair<int, int>> edges;
    if (f.graph == "ring") {
      for (int k = 0; k < N; ++k)
        if (N > 2 || k == 0) edges.emplace_back(k, (k + 1) % N);
    } else if (f.graph == "path") {
      for (int k = 0; k + 1 < N; ++k) edges.emplace_back(k, k + 1);
    } else if (f.graph == "complete") {
      for (int i = 0; i < N; ++i)
        for (int j = i + 1; j < N; ++j) edges.emplace_back(i, j);
    } else {
      for (const auto& [i, j] : f.edges) {
        if (i < 1 || j < 1 || i > N || j > N || i == j) {
          error(f.where, fmt::format("formation edge [{}, {}] must join two different agents among 1..{}", i, j, N));
          return;
        }
        edges.emplace_back(i - 1, j - 1);
      }
    }
    const SymbolTable table = constants_table();
    ex gain;
    std::vector<std::vector<ex>> offset(N);
    try {
      gain = parse_expression(f.gain, table);
      for (int k = 0; k < N; ++k)
        for (const auto& o : f.offsets[k]) offset[k].push_back(parse_expression(o, table));
    } catch (const SpecError& e) {
      errors_.push_back(e);
      return;
    }
    const unsigned ns = static_cast<unsigned>(t_.s.size());
    ex sum = 0;
    for (const auto& [i, j] : edges)
      for (std::size_t c = 0; c < position.size(); ++c) {
        const ex zi = model_.s[i * ns + position[c]].symbol - offset[i][c];
        const ex zj = model_.s[j * ns + position[c]].symbol - offset[j][c];
        sum += GiNaC::pow(zi - zj, 2);
      }
    model_.control.phi_s = gain / 2 * sum;
    model_.control.phi_s_origin = fmt::format("formation (eq. 36), {} graph, {} edges", f.graph, edges.size());
    formation_edges_ = edges;
  }

  std::vector<std::pair<int, int>> formation_edges_;
  const Spec& spec_;
  std::vector<SpecError> errors_;
  AgentSymbols t_;
  GiNaC::matrix template_M_, template_A_, template_tau_;
  ex template_V_ = 0;
  std::vector<SourceLocation> constraint_where_;
  SourceLocation inertia_where_;
  Model model_;
};

}  // namespace

Model build_model(const Spec& spec) { return Builder(spec).build(); }

}  // namespace pcdgen
