#include "analysis/block_decomposition.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "analysis/null_space_estimate.hpp"
#include "spec/limits.hpp"
#include "symbolic/linear_algebra.hpp"
#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {

using GiNaC::ex;
using GiNaC::matrix;

namespace {
matrix mul(const matrix& a, const matrix& b) { return a.mul(b); }
}  // namespace

BlockResult BlockDecomposer::run(std::vector<SpecError>& errors) {
  BlockResult b;
  const unsigned ns = static_cast<unsigned>(block_.s.size()), nr = static_cast<unsigned>(block_.r.size());
  const unsigned n = ns + nr;
  b.M = matrix(n, n);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) b.M(i, j) = model_.M(global(i), global(j));
  b.det_M = n <= 10 ? simplify(b.M.determinant()) : ex(GiNaC::symbol("det_not_computed"));
  if (n <= 10 && is_zero_exactly(b.det_M))
    errors.emplace_back(model_.inertia_where,
                        fmt::format("M is singular: det M = 0 identically for coordinates {}", names()));
  b.C = christoffel(b.M);

  matrix A(static_cast<unsigned>(block_.rows.size()), ns);
  for (unsigned i = 0; i < block_.rows.size(); ++i)
    for (unsigned j = 0; j < ns; ++j) A(i, j) = model_.constraint_s(block_.rows[i], block_.s[j]);
  if (refuse_too_large(errors)) return b;
  const RowReduction rr = row_reduce(A);
  for (unsigned dependent : rr.dependent_rows) {
    const unsigned row = block_.rows[dependent];
    errors.emplace_back(model_.constraint_where[row],
                        fmt::format("constraint rows are dependent: row {} is a combination of the others "
                                    "(the constraint must have full row rank, eq. 3)",
                                    row + 1));
  }
  if (!rr.dependent_rows.empty()) return b;
  if (A.rows() == 0) {
    b.Ds = identity(ns);
    b.basis.validity = BasisValidity::everywhere;
    b.basis.reason = "no constraint rows: Ds = I";
  } else {
    b.basis = choose_null_space(A, model_, block_);
    b.Ds = b.basis.Ds;
  }
  if (normalize_) b.Ds = orthonormalize(b.Ds);
  const unsigned k = b.Ds.cols();

  const matrix M1 = block(b.M, 0, 0, ns, ns), M2 = block(b.M, 0, ns, ns, nr);
  b.M2tDs = simplify_matrix(mul(M2.transpose(), b.Ds));
  const matrix Hs0 = simplify_matrix(mul(mul(b.Ds.transpose(), M1), b.Ds));
  // β from eq. (7) in every case, so that Lemma 1 is checked rather than assumed.
  b.beta = k == 0 ? matrix(ns, nr)
                  : simplify_matrix(mul(mul(b.Ds, Hs0.inverse()), mul(b.Ds.transpose(), M2)).mul_scalar(-1));
  b.S = matrix(n, k + nr);  // eq. (6)
  for (unsigned i = 0; i < ns; ++i) {
    for (unsigned j = 0; j < k; ++j) b.S(i, j) = b.Ds(i, j);
    for (unsigned j = 0; j < nr; ++j) b.S(i, k + j) = b.beta(i, j);
  }
  for (unsigned j = 0; j < nr; ++j) b.S(ns + j, k + j) = 1;

  const matrix H = simplify_matrix(mul(mul(b.S.transpose(), b.M), b.S));  // diag(Hs, Hr)
  b.Hs = block(H, 0, 0, k, k);
  b.Hr = block(H, k, k, nr, nr);
  H_offdiag_ = block(H, 0, k, k, nr);
  const matrix Sdot = time_derivative(b.S, r_, dr_);
  const matrix Q = simplify_matrix(mul(b.S.transpose(), mul(b.M, Sdot).add(mul(b.C, b.S))));  // eq. (11)
  b.Qs = block(Q, 0, 0, k, k);
  b.Qsr = block(Q, 0, k, k, nr);
  b.Qrs = block(Q, k, 0, nr, k);
  b.Qr = block(Q, k, k, nr, nr);
  return b;
}

std::string BlockDecomposer::names() const {
  std::string out;
  for (unsigned i = 0; i < q_.size(); ++i) out += (out.empty() ? "" : ", ") + to_text(q_[i]);
  return out;
}

// Before the row reduction: a basis whose expansions would run for minutes (or exhaust memory)
// is refused at the block's first constraint row, with the estimate and the limit.
bool BlockDecomposer::refuse_too_large(std::vector<SpecError>& errors) const {
  const NullSpaceEstimate e = estimate_null_space(model_, block_);
  const double limit = static_cast<double>(spec_limits().expanded_terms);
  if (!(e.largest() > limit)) return false;
  std::string rows;
  for (unsigned row : block_.rows) rows += (rows.empty() ? "" : ", ") + std::to_string(row + 1);
  errors.emplace_back(
      model_.constraint_where[block_.rows.front()],
      fmt::format("too large: the null space of constraint row{} {} ({} row{} on {} constrained coordinates, "
                  "entries of degree up to {} in {} variables) would need polynomials of about {} terms once "
                  "multiplied out ({}; estimated from the rows' degrees and terms, before computing them); "
                  "simplify the constraint {}",
                  block_.rows.size() > 1 ? "s" : "", rows, block_.rows.size(), block_.rows.size() > 1 ? "s" : "",
                  block_.s.size(), e.degree, e.variables, terms_text(e.largest()), e.what(),
                  limit_hint("expanded-terms")));
  return true;
}

std::string BlockDecomposer::terms_text(double terms) {
  return terms < 1e15 ? std::to_string(std::llround(terms)) : std::string("10^15 or more");
}

matrix BlockDecomposer::identity(unsigned n) {
  matrix I(n, n);
  for (unsigned i = 0; i < n; ++i) I(i, i) = 1;
  return I;
}

// C_ij = Σ_k Γ_ijk q̇_k with Γ_ijk = ½(∂_k M_ij + ∂_j M_ik − ∂_i M_jk), visiting only nonzero
// entries of M and only the coordinates each entry depends on.
matrix BlockDecomposer::christoffel(const matrix& M) const {
  const unsigned n = M.rows();
  matrix C(n, n);
  for (unsigned a = 0; a < n; ++a)
    for (unsigned b = 0; b < n; ++b) {
      const ex& m = M(a, b);
      if (m.is_zero()) continue;
      for (unsigned c = 0; c < n; ++c) {
        if (!m.has(q_[c])) continue;
        const ex d = m.diff(GiNaC::ex_to<GiNaC::symbol>(q_[c])) / 2;
        C(a, b) += d * dq_[c];
        C(a, c) += d * dq_[b];
        C(c, a) -= d * dq_[b];
      }
    }
  return simplify_matrix(C);
}

// Gram–Schmidt on the columns: DsᵀDs = I, as the paper assumes after eq. (7).
matrix BlockDecomposer::orthonormalize(const matrix& D) {
  matrix U(D.rows(), D.cols());
  for (unsigned j = 0; j < D.cols(); ++j) {
    std::vector<ex> v(D.rows());
    for (unsigned i = 0; i < D.rows(); ++i) v[i] = D(i, j);
    for (unsigned l = 0; l < j; ++l) {
      ex dot = 0;
      for (unsigned i = 0; i < D.rows(); ++i) dot += U(i, l) * D(i, j);
      dot = simplify(dot);
      for (unsigned i = 0; i < D.rows(); ++i) v[i] -= dot * U(i, l);
    }
    ex norm2 = 0;
    for (const auto& e : v) norm2 += e * e;
    const ex norm = GiNaC::sqrt(simplify(norm2));
    for (unsigned i = 0; i < D.rows(); ++i) U(i, j) = simplify(v[i] / norm);
  }
  return U;
}

BlockWork decompose_blocks(const Model& model, const std::vector<Block>& blocks, bool normalize,
                           std::vector<SpecError>& errors) {
  BlockWork w;
  w.decomposers.reserve(blocks.size());
  for (const auto& block : blocks) {
    w.decomposers.emplace_back(model, block, normalize);
    w.results.push_back(w.decomposers.back().run(errors));
  }
  return w;
}

std::vector<ZeroSet> basis_degeneracy_sets(const Model& model, const std::vector<Block>& blocks,
                                           const std::vector<BlockResult>& results, const ZeroSetOptions& options) {
  std::vector<RankDropProblem> problems;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (results[i].basis.validity != BasisValidity::not_proved) continue;
    RankDropProblem p;
    p.label = blocks.size() > 1 ? fmt::format("block {}", i + 1) : "";
    p.shape = blocks[i].r;
    const matrix& Ds = results[i].Ds;
    for (unsigned j = 0; j < Ds.rows(); ++j) {  // rows of Ds as vectors: rank k ⇔ some k×k minor ≠ 0
      std::vector<ex> v;
      for (unsigned c = 0; c < Ds.cols(); ++c) v.push_back(Ds(j, c));
      p.columns.push_back(v);
    }
    p.dimension = Ds.cols();
    for (unsigned c : blocks[i].s) {
      std::vector<ex> v;
      for (unsigned row : blocks[i].rows) v.push_back(model.constraint_s(row, c));
      p.exclude_columns.push_back(v);
    }
    p.exclude_dimension = static_cast<unsigned>(blocks[i].rows.size());
    problems.push_back(std::move(p));
  }
  return problems.empty() ? std::vector<ZeroSet>{} : rank_drop_sets(model, problems, options);
}

}  // namespace pcdgen
