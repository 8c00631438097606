#include "analysis/controllability.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>

#include "symbolic/linear_algebra.hpp"
#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;

matrix columns_to_matrix(const std::vector<std::vector<ex>>& cols, unsigned rows) {
  matrix m(rows, static_cast<unsigned>(cols.size()));
  for (unsigned j = 0; j < cols.size(); ++j)
    for (unsigned i = 0; i < rows; ++i) m(i, j) = cols[j][i];
  return m;
}

unsigned generic_rank(const std::vector<std::vector<ex>>& cols, unsigned rows) {
  if (cols.empty()) return 0;
  return static_cast<unsigned>(row_reduce(columns_to_matrix(cols, rows).transpose()).pivot_columns.size());
}

// Conditions under which a spanning set of `dimension`-vectors loses full rank: the factors of the
// gcd of its maximal minors (skipped when there are too many minors to enumerate).
std::vector<std::string> rank_drop_conditions(const std::vector<std::vector<ex>>& cols, unsigned dimension,
                                              const std::vector<ex>& r) {
  std::vector<std::string> out;
  if (cols.size() < dimension || dimension == 0) return out;
  std::vector<unsigned> pick(dimension);
  for (unsigned i = 0; i < dimension; ++i) pick[i] = i;
  const unsigned n = static_cast<unsigned>(cols.size());
  GiNaC::exmap atoms;
  ex g = 0;
  int count = 0;
  for (;;) {
    if (++count > 400) return {"(not enumerated: too many minors)"};
    matrix m(dimension, dimension);
    for (unsigned j = 0; j < dimension; ++j)
      for (unsigned i = 0; i < dimension; ++i) m(i, j) = cols[pick[j]][i];
    const ex minor = GiNaC::normal(simplify(m.determinant()).to_rational(atoms)).numer();
    if (!minor.is_zero()) g = g.is_zero() ? minor : GiNaC::gcd(g, minor);
    if (!g.is_zero() && GiNaC::is_a<GiNaC::numeric>(g)) return out;  // a nonzero constant minor: never drops
    int k = static_cast<int>(dimension) - 1;
    while (k >= 0 && pick[k] == n - dimension + static_cast<unsigned>(k)) --k;
    if (k < 0) break;
    ++pick[k];
    for (unsigned i = static_cast<unsigned>(k) + 1; i < dimension; ++i) pick[i] = pick[i - 1] + 1;
  }
  if (g.is_zero()) return {};  // not of full rank generically: no singular set to speak of
  const ex factored = GiNaC::factor(g);
  std::vector<ex> factors;
  if (GiNaC::is_a<GiNaC::mul>(factored))
    for (std::size_t i = 0; i < factored.nops(); ++i) factors.push_back(factored.op(i));
  else
    factors.push_back(factored);
  for (ex f : factors) {
    if (GiNaC::is_a<GiNaC::power>(f)) f = f.op(0);
    f = simplify(f.subs(atoms));
    // Only conditions on r: factors that are constants (sin² + cos² included) or only involve
    // parameters (positive physical constants) are not singular configurations.
    if (GiNaC::is_a<GiNaC::numeric>(f)) continue;
    if (std::none_of(r.begin(), r.end(), [&](const ex& x) { return f.has(x); })) continue;
    const std::string condition = to_text(f) + " = 0";
    if (std::find(out.begin(), out.end(), condition) == out.end()) out.push_back(condition);
  }
  return out;
}

const GiNaC::symbol& sym(const ex& e) { return GiNaC::ex_to<GiNaC::symbol>(e); }

// Lemma 3 on one block: the columns of Ds and their r-derivatives of increasing order.
RankCondition lemma3_block(const Model& model, const Decomposition& d, const Block& b, unsigned first_col) {
  RankCondition rc;
  const unsigned ns = static_cast<unsigned>(b.s.size());
  rc.dimension = ns;
  std::vector<std::vector<ex>> order_vectors;
  for (unsigned j = 0; j < d.Ds.cols(); ++j) {
    bool in_block = false;
    for (unsigned i : b.s) in_block |= !d.Ds(i, j).is_zero();
    if (!in_block) continue;
    std::vector<ex> v;
    for (unsigned i : b.s) v.push_back(d.Ds(i, j));
    order_vectors.push_back(v);
  }
  (void)first_col;
  std::vector<ex> r_symbols;
  for (unsigned r : b.r) r_symbols.push_back(model.r[r].symbol);
  auto conditions = [&](const std::vector<std::vector<ex>>& span, unsigned rank) {
    return rank == ns ? rank_drop_conditions(span, ns, r_symbols) : std::vector<std::string>{};
  };
  std::vector<std::vector<ex>> all = order_vectors;
  rc.growth.push_back(generic_rank(all, ns));
  rc.singular_set.push_back(conditions(all, rc.growth.back()));
  // Go on past saturation while the span still drops rank somewhere: a higher order may restore it
  // (the hopping robot's order-1 span degenerates at l = 0, its order-2 span does not).
  for (unsigned order = 1; order <= ns + 2 && (rc.growth.back() < ns || !rc.singular_set.back().empty()); ++order) {
    std::vector<std::vector<ex>> next;
    for (const auto& v : order_vectors)
      for (unsigned r : b.r) {
        std::vector<ex> dv;
        bool nonzero = false;
        for (const auto& e : v) {
          dv.push_back(simplify(e.diff(sym(model.r[r].symbol))));
          nonzero |= !dv.back().is_zero();
        }
        if (nonzero) next.push_back(dv);
      }
    if (next.empty()) break;
    all.insert(all.end(), next.begin(), next.end());
    order_vectors = next;
    rc.vectors += static_cast<unsigned>(next.size());
    rc.growth.push_back(generic_rank(all, ns));
    rc.singular_set.push_back(conditions(all, rc.growth.back()));
    if (rc.growth.back() < ns && rc.growth.back() == rc.growth[rc.growth.size() - 2]) break;  // saturated below full
  }
  rc.rank = rc.growth.back();
  rc.depth = static_cast<unsigned>(std::find(rc.growth.begin(), rc.growth.end(), rc.rank) - rc.growth.begin());
  rc.controllable = rc.rank == ns;
  rc.certificates.push_back(certify_rank(model, all, ns, rc.rank));
  rc.certificate_rows.emplace_back();
  for (unsigned i : rc.certificates.back().rows) rc.certificate_rows.back().push_back(model.s[b.s[i]].name);
  if (!rc.controllable) {
    // Ωs: directions w with D̄sᵀ w = 0 for all r (the proof of Theorem 4).
    const matrix omega = null_space(columns_to_matrix(all, ns).transpose());
    for (unsigned j = 0; j < omega.cols(); ++j) {
      std::string w;
      for (unsigned i = 0; i < ns; ++i)
        if (!omega(i, j).is_zero())
          w += fmt::format("{}({})*{}", w.empty() ? "" : " + ", to_text(omega(i, j)), model.s[b.s[i]].name);
      rc.invariant_directions.push_back(w + " cannot be steered (Ωs)");
    }
  }
  return rc;
}

// Chow on one block: brackets of the columns of S in q = (s_b, r_b).
RankCondition chow_block(const Model& model, const Decomposition& d, const Block& b) {
  RankCondition rc;
  std::vector<unsigned> q_idx = b.s;
  for (unsigned r : b.r) q_idx.push_back(model.ns() + r);
  const unsigned n = static_cast<unsigned>(q_idx.size());
  rc.dimension = n;
  const auto q = model.q();
  std::vector<std::vector<ex>> fields;
  for (unsigned j = 0; j < d.S.cols(); ++j) {
    std::vector<ex> v;
    bool in_block = false;
    for (unsigned i : q_idx) {
      v.push_back(d.S(i, j));
      in_block |= !d.S(i, j).is_zero();
    }
    if (in_block) fields.push_back(v);
  }
  auto bracket = [&](const std::vector<ex>& X, const std::vector<ex>& Y) {  // (∂Y/∂q)X − (∂X/∂q)Y
    std::vector<ex> out(n, 0);
    for (unsigned i = 0; i < n; ++i) {
      ex e = 0;
      for (unsigned k = 0; k < n; ++k) {
        const auto& qk = sym(q[q_idx[k]]);
        if (!X[k].is_zero() && Y[i].has(qk)) e += Y[i].diff(qk) * X[k];
        if (!Y[k].is_zero() && X[i].has(qk)) e -= X[i].diff(qk) * Y[k];
      }
      out[i] = simplify(e);
    }
    return out;
  };
  std::vector<ex> r_symbols;
  for (unsigned r : b.r) r_symbols.push_back(model.r[r].symbol);
  auto conditions = [&](const std::vector<std::vector<ex>>& span, unsigned rank) {
    return rank == n ? rank_drop_conditions(span, n, r_symbols) : std::vector<std::string>{};
  };
  std::vector<std::vector<ex>> all = fields, level = fields;
  rc.growth.push_back(generic_rank(all, n));
  rc.singular_set.push_back(conditions(all, rc.growth.back()));
  for (unsigned depth = 1; depth <= n + 1 && (rc.growth.back() < n || !rc.singular_set.back().empty()); ++depth) {
    std::vector<std::vector<ex>> next;
    for (const auto& X : level)
      for (const auto& Y : fields) {
        auto Z = bracket(X, Y);
        if (std::any_of(Z.begin(), Z.end(), [](const ex& e) { return !e.is_zero(); })) next.push_back(Z);
      }
    if (next.empty()) break;
    rc.vectors += static_cast<unsigned>(next.size());
    all.insert(all.end(), next.begin(), next.end());
    level = next;
    rc.growth.push_back(generic_rank(all, n));
    rc.singular_set.push_back(conditions(all, rc.growth.back()));
    if (rc.growth.back() < n && rc.growth.back() == rc.growth[rc.growth.size() - 2]) break;
  }
  rc.rank = rc.growth.back();
  rc.depth = static_cast<unsigned>(std::find(rc.growth.begin(), rc.growth.end(), rc.rank) - rc.growth.begin());
  rc.controllable = rc.rank == n;
  rc.certificates.push_back(certify_rank(model, all, n, rc.rank));
  rc.certificate_rows.emplace_back();
  for (unsigned i : rc.certificates.back().rows) rc.certificate_rows.back().push_back(model.coordinate_name(q_idx[i]));
  return rc;
}

// Blocks combine: ranks and dimensions add; growth per order adds (padded with the last value).
void accumulate(RankCondition& total, const RankCondition& b, const std::string& label) {
  total.rank += b.rank;
  total.dimension += b.dimension;
  total.depth = std::max(total.depth, b.depth);
  total.vectors += b.vectors;
  const std::size_t orders = std::max(total.growth.size(), b.growth.size());
  total.growth.resize(orders, total.growth.empty() ? 0 : total.growth.back());
  total.singular_set.resize(orders);
  for (std::size_t k = 0; k < orders; ++k) {
    total.growth[k] += k < b.growth.size() ? b.growth[k] : b.growth.back();
    if (k < b.singular_set.size())
      for (const auto& c : b.singular_set[k]) total.singular_set[k].push_back(label + c);
  }
  total.invariant_directions.insert(total.invariant_directions.end(), b.invariant_directions.begin(),
                                    b.invariant_directions.end());
  total.certificates.insert(total.certificates.end(), b.certificates.begin(), b.certificates.end());
  total.certificate_rows.insert(total.certificate_rows.end(), b.certificate_rows.begin(), b.certificate_rows.end());
}

}  // namespace

bool RankCondition::certified() const {
  return !certificates.empty() &&
         std::all_of(certificates.begin(), certificates.end(), [](const RankCertificate& c) { return c.certifies(); });
}

Controllability analyse_controllability(const Model& model, const Decomposition& d) {
  Controllability c;
  c.lemma3.controllable = c.chow.controllable = true;
  bool l3 = true, ch = true;
  for (std::size_t i = 0; i < d.blocks.size(); ++i) {
    const Block& b = d.blocks[i];
    const std::string label = d.blocks.size() > 1 ? fmt::format("block {}: ", i + 1) : "";
    const RankCondition lb = lemma3_block(model, d, b, 0);
    const RankCondition cb = chow_block(model, d, b);
    l3 &= lb.controllable;
    ch &= cb.controllable;
    accumulate(c.lemma3, lb, label);
    accumulate(c.chow, cb, label);
  }
  c.lemma3.controllable = l3;
  c.chow.controllable = ch;
  if (model.p() > 0) {
    std::vector<std::vector<ex>> columns(model.ns());
    for (unsigned j = 0; j < model.ns(); ++j)
      for (unsigned i = 0; i < model.p(); ++i) columns[j].push_back(model.constraint_s(i, j));
    c.constraint_singular_set = rank_drop_conditions(columns, model.p(), model.r_symbols());
  }
  c.agree = l3 == ch;
  return c;
}

}  // namespace pcdgen
