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

// The rank at a point never exceeds the generic rank, so full rank at one rational point (exact
// arithmetic, analysis/rank_certificate) is the generic rank, without the symbolic elimination:
// that took minutes on the spans of dense degree-6 entries. Otherwise, row reduction.
unsigned generic_rank(const Model& model, const std::vector<std::vector<ex>>& cols, unsigned rows) {
  if (cols.empty()) return 0;
  const unsigned full = std::min(rows, static_cast<unsigned>(cols.size()));
  const RankCertificate at_point = certify_rank(model, cols, rows, full);
  if (at_point.found && at_point.rank == full) return full;
  return static_cast<unsigned>(row_reduce(columns_to_matrix(cols, rows).transpose()).pivot_columns.size());
}

// Lemma 3 on one block: the columns of Ds and their r-derivatives of increasing order.
// A block's rank condition with its singular sets still to be computed: one problem per order at
// which the span has full rank (-1 elsewhere), solved for all blocks in one batch.
struct PendingRank {
  RankCondition rc;
  std::vector<int> problem;
};

// Queues the rank-drop problem of a full-rank span; true when it is decided already (it never drops),
// so that the caller can stop adding orders.
bool queue_span(const Model& model, const std::vector<std::vector<ex>>& span, unsigned dimension, unsigned rank,
                const Block& b, const std::string& label, PendingRank& pending, std::vector<RankDropProblem>& batch) {
  if (rank < dimension) {
    pending.problem.push_back(-1);
    return false;
  }
  RankDropProblem problem{span, dimension, b.r, label, {}, 0};
  const bool never = rank_never_drops(model, problem);
  pending.problem.push_back(static_cast<int>(batch.size()));
  batch.push_back(std::move(problem));
  return never;
}

PendingRank lemma3_block(const Model& model, const Decomposition& d, const Block& b, const std::string& label,
                         std::vector<RankDropProblem>& batch) {
  PendingRank pending;
  RankCondition& rc = pending.rc;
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
  std::vector<std::vector<ex>> all = order_vectors;
  rc.growth.push_back(generic_rank(model, all, ns));
  bool settled = queue_span(model, all, ns, rc.growth.back(), b, label, pending, batch);
  // Go on past saturation while the span may still drop rank somewhere: a higher order may restore
  // it (the hopping robot's order-1 span degenerates at l = 0, its order-2 span does not). Which
  // orders were needed is decided once the batch is solved (finish_pending).
  for (unsigned order = 1; order <= ns + 2 && !settled; ++order) {
    std::vector<std::vector<ex>> next;
    for (const auto& v : order_vectors)
      for (unsigned r : b.r) {
        std::vector<ex> dv;
        bool nonzero = false;
        for (const auto& e : v) {
          dv.push_back(simplify(e.diff(as_symbol(model.r[r].symbol))));
          nonzero |= !dv.back().is_zero();
        }
        if (nonzero) next.push_back(dv);
      }
    if (next.empty()) break;
    all.insert(all.end(), next.begin(), next.end());
    order_vectors = next;
    rc.vectors += static_cast<unsigned>(next.size());
    rc.growth.push_back(generic_rank(model, all, ns));
    settled = queue_span(model, all, ns, rc.growth.back(), b, label, pending, batch);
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
  return pending;
}

// Chow on one block: brackets of the columns of S in q = (s_b, r_b).
PendingRank chow_block(const Model& model, const Decomposition& d, const Block& b, const std::string& label,
                       std::vector<RankDropProblem>& batch) {
  PendingRank pending;
  RankCondition& rc = pending.rc;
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
        const auto& qk = as_symbol(q[q_idx[k]]);
        if (!X[k].is_zero() && Y[i].has(qk)) e += Y[i].diff(qk) * X[k];
        if (!Y[k].is_zero() && X[i].has(qk)) e -= X[i].diff(qk) * Y[k];
      }
      out[i] = simplify(e);
    }
    return out;
  };
  std::vector<std::vector<ex>> all = fields, level = fields;
  rc.growth.push_back(generic_rank(model, all, n));
  bool settled = queue_span(model, all, n, rc.growth.back(), b, label, pending, batch);
  for (unsigned depth = 1; depth <= n + 1 && !settled; ++depth) {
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
    rc.growth.push_back(generic_rank(model, all, n));
    settled = queue_span(model, all, n, rc.growth.back(), b, label, pending, batch);
    if (rc.growth.back() < n && rc.growth.back() == rc.growth[rc.growth.size() - 2]) break;
  }
  rc.rank = rc.growth.back();
  rc.depth = static_cast<unsigned>(std::find(rc.growth.begin(), rc.growth.end(), rc.rank) - rc.growth.begin());
  rc.controllable = rc.rank == n;
  rc.certificates.push_back(certify_rank(model, all, n, rc.rank));
  rc.certificate_rows.emplace_back();
  for (unsigned i : rc.certificates.back().rows) rc.certificate_rows.back().push_back(model.coordinate_name(q_idx[i]));
  return pending;
}

// The solved sets go in per order; orders computed past the first full-rank order whose set is
// known to be empty were not needed, and are dropped again (with their growth entries).
RankCondition finish_pending(PendingRank pending, const std::vector<ZeroSet>& solved) {
  RankCondition& rc = pending.rc;
  std::size_t keep = rc.growth.size();
  for (std::size_t k = 0; k < rc.growth.size(); ++k) {
    ZeroSet set;
    set.status = ZeroSetStatus::not_applicable;
    set.reason = "the span does not have full rank at this order";
    if (pending.problem[k] >= 0) set = solved[static_cast<std::size_t>(pending.problem[k])];
    rc.singular_set.push_back({set});
    if (keep == rc.growth.size() && set.status == ZeroSetStatus::computed && set.empty()) keep = k + 1;
  }
  rc.growth.resize(keep);
  rc.singular_set.resize(keep);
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
      for (auto set : b.singular_set[k]) {
        set.label = label;
        total.singular_set[k].push_back(std::move(set));
      }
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

bool no_components(const std::vector<ZeroSet>& sets) {
  return std::all_of(sets.begin(), sets.end(), [](const ZeroSet& z) { return z.empty(); });
}

Controllability analyse_controllability(const Model& model, const Decomposition& d, const ZeroSetOptions& zero_sets) {
  Controllability c;
  std::vector<RankDropProblem> batch;
  std::vector<PendingRank> lemma3, chow;
  std::vector<std::string> labels;
  std::vector<int> constraint_problem;
  for (std::size_t i = 0; i < d.blocks.size(); ++i) {
    const Block& b = d.blocks[i];
    labels.push_back(d.blocks.size() > 1 ? fmt::format("block {}", i + 1) : "");
    lemma3.push_back(lemma3_block(model, d, b, labels.back(), batch));
    chow.push_back(chow_block(model, d, b, labels.back(), batch));
    // The constraint's rows lose rank where all p×p minors of the block's As vanish.
    if (b.rows.empty()) continue;
    std::vector<std::vector<ex>> columns(b.s.size());
    for (std::size_t j = 0; j < b.s.size(); ++j)
      for (unsigned row : b.rows) columns[j].push_back(model.constraint_s(row, b.s[j]));
    constraint_problem.push_back(static_cast<int>(batch.size()));
    batch.push_back({columns, static_cast<unsigned>(b.rows.size()), b.r, labels.back(), {}, 0});
  }
  const std::vector<ZeroSet> solved = rank_drop_sets(model, batch, zero_sets);
  bool l3 = true, ch = true;
  for (std::size_t i = 0; i < d.blocks.size(); ++i) {
    const RankCondition lb = finish_pending(std::move(lemma3[i]), solved);
    const RankCondition cb = finish_pending(std::move(chow[i]), solved);
    l3 &= lb.controllable;
    ch &= cb.controllable;
    accumulate(c.lemma3, lb, labels[i]);
    accumulate(c.chow, cb, labels[i]);
  }
  for (int k : constraint_problem) c.constraint_singular_set.push_back(solved[static_cast<std::size_t>(k)]);
  c.lemma3.controllable = l3;
  c.chow.controllable = ch;
  c.agree = l3 == ch;
  return c;
}

}  // namespace pcdgen
