// The agent template's mechanics (Sec. II): M from the kinetic energy (or as given) and M = M(r),
// V(q), the Pfaffian constraint rows acting on s only (eq. 3), and tau = B(q)u + tau0(q).
#include "model/builder.hpp"

#include <fmt/format.h>

#include <new>

#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"
#include "symbolic/trig_canonical.hpp"

namespace pcdgen {
namespace model_building {

// M = ∂²T/∂q̇², term by term on the expanded kinetic energy (sparse: only the velocities a term
// contains are differentiated), with the check that T is exactly a quadratic form.
GiNaC::matrix Builder::inertia_matrix(const SymbolTable& table) {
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
    // Printed and used as simplified, as M from a kinetic energy is: an entry written through
    // ψ + θ that is −l·ma·sin ψ is −l·ma·sin ψ (symbolic/trig_canonical.hpp).
    for (unsigned i = 0; i < n && errors_.empty(); ++i)
      for (unsigned j = 0; j < n && errors_.empty(); ++j)
        guarded(rows[i][j].where, [&] { M(i, j) = simplify(M(i, j)); });
    inertia_where_ = spec_.inertia_where;
    inertia_entry_where_.assign(n, std::vector<SourceLocation>(n, spec_.inertia_where));
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n && j < rows[i].size(); ++j) inertia_entry_where_[i][j] = rows[i][j].where;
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
void Builder::kinetic_energy_terms(const ex& T, GiNaC::matrix& M, const ExprText& text) {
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
      const ex mixed = term.diff(GiNaC::ex_to<GiNaC::symbol>(vel[in[0]])).diff(GiNaC::ex_to<GiNaC::symbol>(vel[in[1]]));
      M(in[0], in[1]) += mixed;
      M(in[1], in[0]) += mixed;
    }
  }
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) M(i, j) = simplify(M(i, j));
}

// Sec. II: M = M(r). Each entry that involves a constrained coordinate is named, at its own place
// in an inertia_matrix (at the kinetic energy otherwise).
void Builder::check_inertia_depends_only_on_r() {
  const unsigned n = template_M_.rows();
  const auto where = [&](unsigned i, unsigned j) {
    return i < inertia_entry_where_.size() && j < inertia_entry_where_[i].size() ? inertia_entry_where_[i][j]
                                                                                 : inertia_where_;
  };
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = i; j < n; ++j)
      for (const auto& c : t_.s) {
        if (!template_M_(i, j).has(c.symbol)) continue;
        // Modulo the trigonometric identities (m*(cos(x)^2 + sin(x)^2) is m): the entry, and its
        // symmetric one, keep the form without c.
        if (const auto free = free_of(template_M_(i, j), c.symbol)) {
          template_M_(i, j) = template_M_(j, i) = simplify(*free);
        } else {
          const std::string qi = i < t_.s.size() ? t_.s[i].name : t_.r[i - t_.s.size()].name;
          const std::string qj = j < t_.s.size() ? t_.s[j].name : t_.r[j - t_.s.size()].name;
          error(where(i, j), fmt::format("M depends on the constrained coordinate {}: entry M[{},{}] = '{}'; the "
                                         "inertia must depend only on r (Sec. II)",
                                         c.name, qi, qj, to_text(template_M_(i, j))));
        }
      }
}

ex Builder::potential_energy(const SymbolTable& table) {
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
GiNaC::matrix Builder::constraint_rows(const SymbolTable& table) {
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
void Builder::constraint_row(unsigned i, const ExprText& text, const SymbolTable& table, GiNaC::matrix& A) {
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
  // Dependence modulo sin² + cos² = 1 and the angle-addition identities: a*(cos(x)^2 + sin(x)^2)
  // does not depend on x, and the row keeps the form that shows it.
  for (unsigned k = 0; k < ns; ++k) {
    ex entry = simplify(coeff[k]);
    for (const auto& c : t_.s) {
      if (!entry.has(c.symbol)) continue;
      if (const auto free = free_of(entry, c.symbol))
        entry = simplify(*free);
      else
        error(text.where, fmt::format("constraint {} depends on the constrained coordinate {} (its "
                                      "coefficient of {} is '{}'); it must depend only on r (eq. 3)",
                                      i + 1, c.name, t_.ds[k].name, to_text(coeff[k])));
    }
    A(i, k) = entry;
  }
}

GiNaC::matrix Builder::generalized_forces(const SymbolTable& table) {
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

}  // namespace model_building

}  // namespace pcdgen
