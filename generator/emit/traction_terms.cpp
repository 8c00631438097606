#include "emit/traction_terms.hpp"

#include <map>
#include <set>

#include "analysis/union_find.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {

using GiNaC::ex;
using GiNaC::matrix;

matrix constraint_multipliers(const Model& model, const Decomposition& d, const ControlTerms& c,
                              const std::vector<GiNaC::symbol>& v, const std::vector<GiNaC::symbol>& dv,
                              const GiNaC::exmap& at_dq, const matrix& dq) {
  const unsigned n = model.n(), ns = model.ns(), p = model.p();
  const std::vector<ex> q = model.q();
  // q̈ = S v̇ + Ṡ v, Ṡ v = Σ_j (Σ_k ∂S_ij/∂q_k q̇_k) v_j, over S's nonzero entries.
  matrix qdd(n, 1);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < d.S.cols(); ++j) {
      const ex& entry = d.S(i, j);
      if (entry.is_zero()) continue;
      ex rate = 0;
      for (unsigned k = 0; k < n; ++k)
        if (entry.has(q[k])) rate += entry.diff(GiNaC::ex_to<GiNaC::symbol>(q[k])) * dq(k, 0);
      qdd(i, 0) += entry * dv[j] + rate * v[j];
    }
  // The s rows of M q̈ + C q̇ + ∂V/∂q − τ, τ = B u + τ0: what the constraint has to supply.
  matrix residual(ns, 1);
  for (unsigned i = 0; i < ns; ++i) {
    ex sum = c.grad_V(i, 0) - c.tau0(i, 0);
    for (unsigned j = 0; j < n; ++j) {
      if (!model.M(i, j).is_zero()) sum += model.M(i, j) * qdd(j, 0);
      if (!d.C(i, j).is_zero()) sum += d.C(i, j).subs(at_dq) * dq(j, 0);
    }
    for (unsigned k = 0; k < c.B.cols(); ++k)
      if (!c.B(i, k).is_zero()) sum -= c.B(i, k) * model.inputs[k].symbol;
    residual(i, 0) = sum.subs(at_dq);
  }
  // As Asᵀ by the rows' shared columns, and its blocks.
  const matrix& A_s = model.constraint_s;
  std::map<unsigned, std::vector<unsigned>> rows_of_column;
  for (unsigned a = 0; a < p; ++a)
    for (unsigned j = 0; j < ns; ++j)
      if (!A_s(a, j).is_zero()) rows_of_column[j].push_back(a);
  std::map<std::pair<unsigned, unsigned>, ex> gram;
  for (const auto& [j, rows] : rows_of_column)
    for (unsigned a : rows)
      for (unsigned b : rows) gram[{a, b}] += A_s(a, j) * A_s(b, j);
  UnionFind blocks(p);  // rows coupled through As Asᵀ share a block
  for (auto& [ab, value] : gram) {
    value = simplify(value);
    if (ab.first != ab.second && !is_zero_exactly(value)) blocks.unite(ab.first, ab.second);
  }
  std::map<unsigned, std::vector<unsigned>> members;
  for (unsigned a = 0; a < p; ++a) members[blocks.find(a)].push_back(a);
  matrix lambda(p, 1);
  for (const auto& [root, rows] : members) {
    const auto size = static_cast<unsigned>(rows.size());
    matrix G(size, size), rhs(size, 1);
    for (unsigned x = 0; x < size; ++x) {
      for (unsigned y = 0; y < size; ++y)
        if (const auto it = gram.find({rows[x], rows[y]}); it != gram.end()) G(x, y) = it->second;
      ex sum = 0;
      for (unsigned j = 0; j < ns; ++j)
        if (!A_s(rows[x], j).is_zero()) sum += A_s(rows[x], j) * residual(j, 0);
      rhs(x, 0) = sum;
    }
    // As has full row rank (Sec. II), so each block of As Asᵀ is invertible.
    const matrix solved = size == 1 ? matrix{{rhs(0, 0) / G(0, 0)}} : G.inverse().mul(rhs);
    // sin² + cos² = 1 and the like cancelled: the C++ evaluates the short form.
    for (unsigned x = 0; x < size; ++x) lambda(rows[x], 0) = simplify(solved(x, 0));
  }
  return lambda;
}

TractionTerms traction_terms(const Model& model, const Decomposition& d, const ControlTerms& c,
                             const std::vector<GiNaC::symbol>& v, const std::vector<GiNaC::symbol>& dv,
                             const GiNaC::exmap& at_dq, const matrix& dq) {
  const auto& contacts = model.traction.contacts;
  TractionTerms out{matrix(static_cast<unsigned>(contacts.size()), 1),
                    matrix(static_cast<unsigned>(contacts.size()), 1)};
  if (contacts.empty()) return out;
  const matrix lambda = constraint_multipliers(model, d, c, v, dv, at_dq, dq);
  GiNaC::exmap at = at_dq;
  for (unsigned a = 0; a < model.traction.multipliers.size(); ++a)
    at[model.traction.multipliers[a].symbol] = lambda(a, 0);
  for (unsigned k = 0; k < contacts.size(); ++k) {
    ex sum = 0;
    for (const ex& f : contacts[k].force) sum += GiNaC::pow(f.subs(at), 2);
    out.force2(k, 0) = sum;
    out.normal(k, 0) = contacts[k].normal.subs(at_dq);
  }
  return out;
}

}  // namespace pcdgen
