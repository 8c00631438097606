#include "analysis/decomposition.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <new>
#include <optional>

#include "analysis/definiteness.hpp"
#include "analysis/null_space_estimate.hpp"
#include "analysis/numeric.hpp"
#include "analysis/witness.hpp"
#include "spec/diagnostic.hpp"
#include "spec/limits.hpp"
#include "symbolic/linear_algebra.hpp"
#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {
namespace {

// Symmetric A (entries in the model's symbols) positive definite at the point, by LDLᵀ with CLN
// at 60 digits: every pivot above 1e-40 times the largest diagonal entry. For the matrices whose
// double eigenvalues are too close to zero, relative to the largest, to tell the sign.
bool positive_definite_precisely(const GiNaC::matrix& A, const GiNaC::exmap& at) {
  const long saved = GiNaC::Digits;
  GiNaC::Digits = 60;
  bool definite = true;
  try {
    const unsigned n = A.rows();
    std::vector<std::vector<GiNaC::numeric>> a(n, std::vector<GiNaC::numeric>(n));
    GiNaC::numeric scale = 0;
    for (unsigned i = 0; i < n && definite; ++i)
      for (unsigned j = 0; j < n && definite; ++j) {
        const GiNaC::ex v = A(i, j).subs(at).evalf();
        if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real())
          definite = false;
        else
          a[i][j] = GiNaC::ex_to<GiNaC::numeric>(v);
        if (definite && i == j && abs(a[i][i]) > scale) scale = abs(a[i][i]);
      }
    const GiNaC::numeric floor = scale * GiNaC::numeric(1, 10).power(40);
    std::vector<GiNaC::numeric> d(n);
    std::vector<std::vector<GiNaC::numeric>> L(n, std::vector<GiNaC::numeric>(n));
    for (unsigned k = 0; k < n && definite; ++k) {
      GiNaC::numeric pivot = a[k][k];
      for (unsigned j = 0; j < k; ++j) pivot -= L[k][j] * L[k][j] * d[j];
      if (!(pivot > floor) || scale.is_zero()) {
        definite = false;
        break;
      }
      d[k] = pivot;
      for (unsigned i = k + 1; i < n; ++i) {
        GiNaC::numeric v = a[i][k];
        for (unsigned j = 0; j < k; ++j) v -= L[i][j] * L[k][j] * d[j];
        L[i][k] = v / pivot;
      }
    }
  } catch (const std::bad_alloc&) {
    GiNaC::Digits = saved;
    throw;
  } catch (const std::exception&) {
    definite = false;  // no value at this point: not shown definite
  }
  GiNaC::Digits = saved;
  return definite;
}

using GiNaC::ex;
using GiNaC::matrix;

matrix mul(const matrix& a, const matrix& b) { return a.mul(b); }

// Everything about one block, in the block's local coordinates q_b = [s_b; r_b].
struct BlockResult {
  matrix M, C, Ds, beta, S, Hs, Hr, Qs, Qsr, Qrs, Qr, M2tDs;
  ex det_M;
  BasisChoice basis;
};

class BlockDecomposer {
 public:
  BlockDecomposer(const Model& model, const Block& block, bool normalize)
      : model_(model), block_(block), normalize_(normalize) {
    for (unsigned i : block.s) q_.push_back(model.s[i].symbol), dq_.push_back(model.ds[i].symbol);
    for (unsigned i : block.r) {
      q_.push_back(model.r[i].symbol), dq_.push_back(model.dr[i].symbol);
      r_.push_back(model.r[i].symbol), dr_.push_back(model.dr[i].symbol);
    }
  }

  BlockResult run(std::vector<SpecError>& errors) {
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

  const matrix& H_offdiag() const { return H_offdiag_; }
  const std::vector<ex>& r() const { return r_; }
  const std::vector<ex>& dr() const { return dr_; }
  const std::vector<ex>& q() const { return q_; }
  const std::vector<ex>& dq() const { return dq_; }

  unsigned global(unsigned local) const {
    return local < block_.s.size() ? block_.s[local] : model_.ns() + block_.r[local - block_.s.size()];
  }

 private:
  std::string names() const {
    std::string out;
    for (unsigned i = 0; i < q_.size(); ++i) out += (out.empty() ? "" : ", ") + to_text(q_[i]);
    return out;
  }

  // Before the row reduction: a basis whose expansions would run for minutes (or exhaust memory)
  // is refused at the block's first constraint row, with the estimate and the limit.
  bool refuse_too_large(std::vector<SpecError>& errors) const {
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

  static std::string terms_text(double terms) {
    return terms < 1e15 ? std::to_string(std::llround(terms)) : std::string("10^15 or more");
  }

  static matrix identity(unsigned n) {
    matrix I(n, n);
    for (unsigned i = 0; i < n; ++i) I(i, i) = 1;
    return I;
  }

  // C_ij = Σ_k Γ_ijk q̇_k with Γ_ijk = ½(∂_k M_ij + ∂_j M_ik − ∂_i M_jk), visiting only nonzero
  // entries of M and only the coordinates each entry depends on.
  matrix christoffel(const matrix& M) const {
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
  static matrix orthonormalize(const matrix& D) {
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

  const Model& model_;
  const Block& block_;
  bool normalize_;
  std::vector<ex> q_, dq_, r_, dr_;
  matrix H_offdiag_;
};

// Copies a block's local matrix into the global one at the given row/column index lists.
void place(matrix& global, const matrix& local, const std::vector<unsigned>& rows, const std::vector<unsigned>& cols) {
  for (unsigned i = 0; i < local.rows(); ++i)
    for (unsigned j = 0; j < local.cols(); ++j) global(rows[i], cols[j]) = local(i, j);
}

std::vector<unsigned> range(unsigned from, unsigned count) {
  std::vector<unsigned> out(count);
  for (unsigned i = 0; i < count; ++i) out[i] = from + i;
  return out;
}

struct ZeroClaim {
  Claim claim;
  std::vector<ex> undecided;  // residual entries neither proved zero nor refuted
  void check(const Model& model, const matrix& m, const std::string& name) {
    check_zero_entries(model, m, name, claim, undecided);
  }
};

matrix skew_residual(const matrix& X) { return X.add(X.transpose()); }

// For the blocks whose Ds is not proved a basis: where it loses column rank while As does not.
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

}  // namespace

Truth Decomposition::basis_valid() const {
  Truth verdict = Truth::yes;
  for (std::size_t i = 0; i < basis_validity.size(); ++i) {
    if (basis_validity[i] != BasisValidity::not_proved) continue;
    const ZeroSet* z = nullptr;
    for (const auto& set : basis_degeneracy)
      if (set.label == (blocks.size() > 1 ? fmt::format("block {}", i + 1) : "")) z = &set;
    if (!z || z->status != ZeroSetStatus::computed) {
      verdict = Truth::not_decided;
      continue;
    }
    for (const auto& c : z->components) {
      if (c.in_bounds == "yes") return Truth::no;
      if (c.in_bounds != "no") verdict = Truth::not_decided;
    }
  }
  return verdict;
}

// Zero at the spec's exact parameter values although not for every value (m_a·l_a = m_c·l_c).
bool zero_at_parameter_values(const Model& model, const ex& e) {
  const GiNaC::exmap values = fixed_parameter_values(model);
  if (std::none_of(values.begin(), values.end(), [&](const auto& v) { return e.has(v.first); })) return false;
  return zero_test(e.subs(values, GiNaC::subs_options::no_pattern)).verdict == ZeroVerdict::zero;
}

// Collects, over all blocks, the symbolic verdict for "every entry of f(block) is zero": proved if
// every entry is proved zero; refuted as soon as one entry has a witness (a point where it is
// provably nonzero); otherwise not decided, keeping the undecided entries for the 50-digit evidence.
void check_zero_entries(const Model& model, const matrix& m, const std::string& matrix_name, Claim& claim,
                        std::vector<ex>& undecided) {
  {
    for (unsigned i = 0; i < m.rows(); ++i)
      for (unsigned j = 0; j < m.cols(); ++j) {
        const ZeroTest test = zero_test(m(i, j));
        if (test.verdict == ZeroVerdict::zero) continue;
        const std::string entry = fmt::format("{}[{},{}]", matrix_name, i + 1, j + 1);
        if (zero_at_parameter_values(model, m(i, j))) {
          claim.at_parameter_values.push_back(entry);
          continue;
        }
        const bool listed = claim.failures.size() < 12;
        // One witness refutes the claim; after that, further entries are only listed.
        std::optional<Witness> witness;
        if (claim.symbolic != Verdict::refuted || listed) witness = find_witness(model, m(i, j), entry);
        if (witness && claim.symbolic != Verdict::refuted) {
          claim.symbolic = Verdict::refuted;
          claim.witness = witness;
        }
        std::string why = witness ? fmt::format("nonzero at {}: {}", witness->point, witness->value)
                                  : "not decided: " + (test.verdict == ZeroVerdict::nonzero
                                                           ? std::string("the numerator is a nonzero polynomial, but "
                                                                         "no rational point tried gives a value")
                                                           : test.reason);
        if (!witness) {
          if (claim.symbolic != Verdict::refuted) claim.symbolic = Verdict::not_decided;
          if (claim.undecided.empty()) claim.undecided = entry + ": " + why.substr(std::string("not decided: ").size());
          undecided.push_back(m(i, j));
        }
        if (listed) claim.failures.push_back(fmt::format("{} = {}  ({})", entry, to_text(simplify(m(i, j))), why));
      }
  }
}

// The 50-digit evidence of a claim that is not decided: the largest |residual| of its undecided
// entries at the sample points (the double-precision check's points, evaluated exactly).
void add_evidence(Claim& c, const std::vector<ex>& residuals, const std::vector<GiNaC::exmap>& points) {
  if (c.symbolic != Verdict::not_decided || residuals.empty()) return;
  std::optional<GiNaC::numeric> largest = GiNaC::numeric(0);
  for (std::size_t k = 0; k < residuals.size() && k < 12 && largest; ++k) {
    const auto v = largest_residual(residuals[k], points);
    largest = v ? std::optional<GiNaC::numeric>(
                      std::max(*largest, *v, [](const GiNaC::numeric& a, const GiNaC::numeric& b) { return a < b; }))
                : std::nullopt;
  }
  c.evidence = largest ? fmt::format("largest |residual| at {} sample points: {} (CLN, 60 digits)", points.size(),
                                     decimal_text(*largest))
                       : "the residual does not evaluate to a real number at a sample point";
}

const char* verdict_text(Verdict v) {
  switch (v) {
    case Verdict::proved:
      return "proved";
    case Verdict::refuted:
      return "refuted";
    case Verdict::not_decided:
      return "not decided";
    case Verdict::not_attempted:
      return "not attempted";
  }
  return "not attempted";
}

const char* truth_text(Truth t) {
  switch (t) {
    case Truth::yes:
      return "yes";
    case Truth::no:
      return "no";
    case Truth::not_decided:
      return "not decided";
  }
  return "not decided";
}

Truth Claim::holds() const {
  if (symbolic == Verdict::refuted) return Truth::no;
  // A numeric failure is in double precision: evidence, not a witness, so it cannot refute.
  if (symbolic == Verdict::not_decided || !numeric || !failures.empty()) return Truth::not_decided;
  return Truth::yes;
}

Truth all_hold(const std::vector<Claim>& claims) {
  Truth out = Truth::yes;
  for (const auto& c : claims) {
    const Truth t = c.holds();
    if (t == Truth::no) return Truth::no;
    if (t == Truth::not_decided) out = Truth::not_decided;
  }
  return out;
}

Truth Decomposition::structure_ok() const { return all_hold(structure); }

Truth Decomposition::prop1_holds() const { return all_hold(prop1); }

Truth Decomposition::theorems_2_3_apply(std::string* why) const {
  std::string refuted, undecided;
  auto add = [](std::string& list, const std::string& item) { list += (list.empty() ? "" : "; ") + item; };
  if (beta_verdict == Truth::no)
    add(refuted, "β ≠ 0 (Lemma 1)" + (beta_nonzero.empty() ? std::string() : ": " + beta_nonzero.front()));
  if (beta_verdict == Truth::not_decided) add(undecided, "β = 0 (Lemma 1)");
  std::vector<Claim> needed = prop1;
  for (const auto& c : structure)
    if (c.id == "M_positive_definite") needed.insert(needed.begin(), c);
  for (const auto& c : needed) {
    const std::string witness =
        c.witness ? ": " + c.witness->entry + " = " + c.witness->value + " at " + c.witness->point : "";
    if (c.holds() == Truth::no) add(refuted, c.id + " (" + c.statement + ")" + witness);
    if (c.holds() == Truth::not_decided) add(undecided, c.id + " (" + c.statement + ")");
  }
  const Truth out = !refuted.empty() ? Truth::no : !undecided.empty() ? Truth::not_decided : Truth::yes;
  if (why)
    *why = out == Truth::no ? "refuted: " + refuted : out == Truth::not_decided ? "not decided: " + undecided : "";
  return out;
}

namespace {

// Each block decomposed on its own; the global matrices are block-diagonal assemblies of these.
struct BlockWork {
  std::vector<BlockResult> results;
  std::vector<BlockDecomposer> decomposers;  // they refer to the blocks, which must outlive them
};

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

// The blocks' matrices placed into the global Ds, β, S (eqs. 6-7), H and Q (eq. 11).
void assemble(const Model& model, const std::vector<BlockResult>& results, Decomposition& d) {
  const unsigned n = model.n(), ns = model.ns(), nr = model.nr();
  unsigned K = 0;
  std::vector<std::vector<unsigned>> nu_cols;  // global νs columns of each block
  for (const auto& b : results) {
    nu_cols.push_back(range(K, b.Ds.cols()));
    K += b.Ds.cols();
  }
  d.nu_columns = nu_cols;
  if (K == 0)
    throw SpecErrors(
        {SpecError(model.constraint_where.empty() ? SourceLocation{model.file, 0, 0} : model.constraint_where[0],
                   fmt::format("the null space of the constraint is empty: {} independent rows on {} "
                               "constrained coordinates leave no admissible motion of s",
                               model.p(), ns))});

  d.C = matrix(n, n), d.Ds = matrix(ns, K), d.beta = matrix(ns, nr), d.S = matrix(n, K + nr);
  d.Hs = matrix(K, K), d.Hr = matrix(nr, nr), d.Qs = matrix(K, K), d.Qsr = matrix(K, nr);
  d.Qrs = matrix(nr, K), d.Qr = matrix(nr, nr), d.M2tDs = matrix(nr, K);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const Block& blk = d.blocks[i];
    const BlockResult& b = results[i];
    std::vector<unsigned> q_idx = blk.s;
    for (unsigned r : blk.r) q_idx.push_back(ns + r);
    std::vector<unsigned> S_cols = nu_cols[i];
    for (unsigned r : blk.r) S_cols.push_back(K + r);
    place(d.C, b.C, q_idx, q_idx);
    place(d.Ds, b.Ds, blk.s, nu_cols[i]);
    place(d.beta, b.beta, blk.s, blk.r);
    place(d.S, b.S, q_idx, S_cols);
    place(d.Hs, b.Hs, nu_cols[i], nu_cols[i]);
    place(d.Hr, b.Hr, blk.r, blk.r);
    place(d.Qs, b.Qs, nu_cols[i], nu_cols[i]);
    place(d.Qsr, b.Qsr, nu_cols[i], blk.r);
    place(d.Qrs, b.Qrs, blk.r, nu_cols[i]);
    place(d.Qr, b.Qr, blk.r, blk.r);
    place(d.M2tDs, b.M2tDs, blk.r, nu_cols[i]);
    d.det_M.push_back(b.det_M);
    d.basis_validity.push_back(b.basis.validity);
    d.basis_reason.push_back(b.basis.reason);
  }
}

ZeroClaim zero_claim(std::string id, std::string statement, std::string method) {
  ZeroClaim z;
  z.claim.id = std::move(id), z.claim.statement = std::move(statement), z.claim.method = std::move(method);
  z.claim.symbolic = Verdict::proved;
  return z;
}

// The claims of Sec. II and Prop. 1, each an exact zero test per block; definiteness of M, Hs and Hr
// over the bounds is joined in record_claims (M_pd has no zero test).
struct StructureClaims {
  ZeroClaim M_sym = zero_claim("M_symmetric", "M is symmetric", "exact zero test of M - Mᵀ");
  ZeroClaim M_skew = zero_claim("Mdot_minus_2C_skew", "Ṁ - 2C is skew-symmetric (C from Christoffel symbols)",
                                "exact zero test of (Ṁ - 2C) + (Ṁ - 2C)ᵀ");
  ZeroClaim ADs = zero_claim("constraint_annihilates_Ds", "As(r) Ds(r) = 0 and Ds has full column rank",
                             "exact zero test of As·Ds; rank by exact row reduction");
  ZeroClaim H_diag = zero_claim("kinetic_energy_decomposes", "SᵀMS = diag(Hs, Hr): κ = ½νsᵀHsνs + ½ṙᵀHrṙ (Prop. 1, 4)",
                                "exact zero test of the off-diagonal block of SᵀMS");
  ZeroClaim Hs_sym = zero_claim("Hs_spd", "Hs is symmetric positive definite on the bounds (Prop. 1, 1)",
                                "exact zero test of Hs - Hsᵀ");
  ZeroClaim Hr_sym = zero_claim("Hr_spd", "Hr is symmetric positive definite on the bounds (Prop. 1, 1)",
                                "exact zero test of Hr - Hrᵀ");
  ZeroClaim Hs_skew = zero_claim("Hsdot_minus_2Qs_skew", "Ḣs - 2Qs is skew-symmetric (Prop. 1, 2)",
                                 "exact zero test of (Ḣs - 2Qs) + (Ḣs - 2Qs)ᵀ");
  ZeroClaim Hr_skew = zero_claim("Hrdot_minus_2Qr_skew", "Ḣr - 2Qr is skew-symmetric (Prop. 1, 2)",
                                 "exact zero test of (Ḣr - 2Qr) + (Ḣr - 2Qr)ᵀ");
  ZeroClaim Q_anti = zero_claim("Qsr_eq_minus_Qrs_T", "Qsr = -Qrsᵀ (Prop. 1, 3)", "exact zero test of Qsr + Qrsᵀ");
  ZeroClaim M_pd = numeric_only("M_positive_definite", "M is positive definite on the bounds", "");

  std::vector<ZeroClaim*> zero_tests() {
    return {&M_sym, &M_skew, &ADs, &H_diag, &Hs_sym, &Hr_sym, &Hs_skew, &Hr_skew, &Q_anti};
  }

 private:
  static ZeroClaim numeric_only(std::string id, std::string statement, std::string method) {
    ZeroClaim z = zero_claim(std::move(id), std::move(statement), std::move(method));
    z.claim.symbolic = Verdict::not_attempted;
    return z;
  }
};

// The symbolic half of every claim. `exact` (under --normalize): the blocks on the exact basis.
void prove_symbolically(const Model& model, const Decomposition& d, const BlockWork& work, const BlockWork* exact,
                        StructureClaims& claims) {
  auto& [M_sym, M_skew, ADs, H_diag, Hs_sym, Hr_sym, Hs_skew, Hr_skew, Q_anti, M_pd] = claims;
  (void)M_pd;
  using BlockCheck = std::function<void(ZeroClaim&, std::size_t, const BlockResult&, const BlockDecomposer&)>;
  const std::vector<std::pair<ZeroClaim*, BlockCheck>> basis_checks = {
      {&ADs,
       [&](ZeroClaim& z, std::size_t i, const BlockResult& b, const BlockDecomposer&) {
         matrix A(static_cast<unsigned>(d.blocks[i].rows.size()), static_cast<unsigned>(d.blocks[i].s.size()));
         for (unsigned r = 0; r < A.rows(); ++r)
           for (unsigned c = 0; c < A.cols(); ++c) A(r, c) = model.constraint_s(d.blocks[i].rows[r], d.blocks[i].s[c]);
         if (A.rows() > 0) z.check(model, A.mul(b.Ds), "As·Ds");
       }},
      {&H_diag, [&](ZeroClaim& z, std::size_t, const BlockResult&,
                    const BlockDecomposer& bd) { z.check(model, bd.H_offdiag(), "(SᵀMS)[s,r]"); }},
      {&Hs_sym, [&](ZeroClaim& z, std::size_t, const BlockResult& b,
                    const BlockDecomposer&) { z.check(model, b.Hs.sub(b.Hs.transpose()), "Hs - Hsᵀ"); }},
      {&Hr_sym, [&](ZeroClaim& z, std::size_t, const BlockResult& b,
                    const BlockDecomposer&) { z.check(model, b.Hr.sub(b.Hr.transpose()), "Hr - Hrᵀ"); }},
      {&Hs_skew,
       [&](ZeroClaim& z, std::size_t, const BlockResult& b, const BlockDecomposer& bd) {
         z.check(model, skew_residual(time_derivative(b.Hs, bd.r(), bd.dr()).sub(b.Qs.mul_scalar(2))),
                 "(Ḣs-2Qs)+(Ḣs-2Qs)ᵀ");
       }},
      {&Hr_skew,
       [&](ZeroClaim& z, std::size_t, const BlockResult& b, const BlockDecomposer& bd) {
         z.check(model, skew_residual(time_derivative(b.Hr, bd.r(), bd.dr()).sub(b.Qr.mul_scalar(2))),
                 "(Ḣr-2Qr)+(Ḣr-2Qr)ᵀ");
       }},
      {&Q_anti, [&](ZeroClaim& z, std::size_t, const BlockResult& b,
                    const BlockDecomposer&) { z.check(model, b.Qsr.add(b.Qrs.transpose()), "Qsr + Qrsᵀ"); }},
  };
  for (std::size_t i = 0; i < work.results.size(); ++i) {
    const BlockResult& b = work.results[i];
    const BlockDecomposer& bd = work.decomposers[i];
    M_sym.check(model, b.M.sub(b.M.transpose()), "M - Mᵀ");
    const matrix Mdot = time_derivative(b.M, bd.q(), bd.dq());
    M_skew.check(model, skew_residual(Mdot.sub(b.C.mul_scalar(2))), "(Ṁ-2C)+(Ṁ-2C)ᵀ");
  }
  // With --normalize, the claims that involve Ds are first decided on the exact basis Ds (rational
  // in sin/cos, no square roots). Gram-Schmidt gives Ds_n = Ds·R⁻¹, R the exact Cholesky factor of
  // DsᵀDs (invertible where Ds has full column rank), so S_n = S·T with T = diag(R⁻¹, I), and by
  // eqs. (6), (11): As·Ds_n = (As·Ds)R⁻¹; (S_nᵀMS_n)[s,r] = R⁻ᵀ(SᵀMS)[s,r]; Hs_n = R⁻ᵀHsR⁻¹; Hr_n = Hr;
  // Q_n = TᵀQT + TᵀHṪ, hence (Ḣ_n − 2Q_n) + (Ḣ_n − 2Q_n)ᵀ = Tᵀ[(Ḣ − 2Q) + (Ḣ − 2Q)ᵀ]T (the terms
  // ṪᵀHT − TᵀHṪ are skew) and, H being block-diagonal, Qsr_n + Qrs_nᵀ = R⁻ᵀ(Qsr + Qrsᵀ). Each residual
  // of the normalised basis is the exact one multiplied by invertible factors, so an exact-basis
  // proof is a proof for the normalised matrices. A claim not proved that way is decided on the
  // normalised matrices themselves (square roots as algebraic atoms, witnesses at their points).
  for (const auto& [z, check] : basis_checks) {
    if (exact) {
      ZeroClaim on_exact = *z;
      for (std::size_t i = 0; i < exact->results.size(); ++i)
        check(on_exact, i, exact->results[i], exact->decomposers[i]);
      if (on_exact.claim.symbolic == Verdict::proved) {
        z->claim.method += " (on the exact basis Ds; carried over to Ds·R⁻¹, see docs/design.md)";
        continue;
      }
    }
    for (std::size_t i = 0; i < work.results.size(); ++i) check(*z, i, work.results[i], work.decomposers[i]);
  }
}

// The numeric half: every claim evaluated again at sample points, block by block (linear in the
// number of agents), and β of eq. (7) recomputed from the numbers of M and Ds for Lemma 1.
// Returns the points, kept for the 50-digit evidence of undecided claims.
std::vector<GiNaC::exmap> check_numerically(const Model& model, const Decomposition& d, const BlockWork& work,
                                            int samples, StructureClaims& claims, Claim& lemma1_numeric) {
  auto& [M_sym, M_skew, ADs, H_diag, Hs_sym, Hr_sym, Hs_skew, Hr_skew, Q_anti, M_pd] = claims;
  const std::vector<BlockResult>& results = work.results;
  const std::vector<BlockDecomposer>& decomposers = work.decomposers;
  Sampler sampler(model);
  const auto q = model.q(), dq = model.dq();
  std::vector<ex> r_sym = model.r_symbols(), dr_sym = model.dr_symbols();
  auto numeric_zero = [&](Claim& c, const Eigen::MatrixXd& residual, double scale) {
    const double res = residual.size() ? residual.cwiseAbs().maxCoeff() : 0.0;
    c.residual = std::max(c.residual, res);
    if (res > 1e-9 * std::max(1.0, scale)) c.numeric = false;
  };
  // Definiteness is scale-free: M with Ih = 2e12 and eigenvalue 1.5 is positive definite. The
  // double-precision eigenvalues are trusted where rounding (about n·ε·|λ|max) cannot change the
  // sign of the smallest; within that band an LDLᵀ at 60 digits decides.
  auto numeric_pd = [&](Claim& c, const Eigen::MatrixXd& m, const matrix& symbolic, const SamplePoint& at,
                        const std::string& what) {
    if (m.rows() == 0) return;
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues();
    const double lo = ev.minCoeff(), hi = ev.cwiseAbs().maxCoeff();
    const double rounding = 64.0 * static_cast<double>(m.rows()) * std::numeric_limits<double>::epsilon() * hi;
    c.residual = std::max(c.residual, -lo);
    const bool definite =
        hi > 0 && (lo > rounding || (lo >= -rounding && positive_definite_precisely(symbolic, at.values)));
    if (!definite) {
      c.numeric = false;
      if (c.failures.size() < 4)
        c.failures.push_back(fmt::format("{} has eigenvalue {:.3g} at {}", what, lo, at.describe_r(model)));
    }
  };
  for (ZeroClaim* z : claims.zero_tests()) z->claim.numeric = true, z->claim.samples = samples;
  M_pd.claim.numeric = true, M_pd.claim.samples = samples;
  // Per-block numeric evaluation keeps the cost linear in the number of agents.
  std::vector<GiNaC::exmap> points;  // kept for the 50-digit evidence of undecided claims
  for (int k = 0; k < samples; ++k) {
    const SamplePoint at = sampler.next();
    points.push_back(at.values);
    try {
      for (std::size_t i = 0; i < results.size(); ++i) {
        const BlockResult& b = results[i];
        const BlockDecomposer& bd = decomposers[i];
        const Eigen::MatrixXd M = evaluate(b.M, at.values);
        numeric_pd(M_pd.claim, M, b.M, at, "M");
        numeric_zero(M_sym.claim, M - M.transpose(), M.norm());
        const Eigen::MatrixXd Mdot = evaluate(time_derivative(b.M, bd.q(), bd.dq()), at.values);
        const Eigen::MatrixXd X = Mdot - 2 * evaluate(b.C, at.values);
        numeric_zero(M_skew.claim, X + X.transpose(), Mdot.norm());
        const Eigen::MatrixXd S = evaluate(b.S, at.values), H = S.transpose() * M * S;
        const unsigned kk = b.Ds.cols();
        numeric_zero(H_diag.claim, H.block(0, kk, kk, H.cols() - kk), H.norm());
        const Eigen::MatrixXd Hs = evaluate(b.Hs, at.values), Hr = evaluate(b.Hr, at.values);
        numeric_zero(Hs_sym.claim, Hs - H.block(0, 0, kk, kk), H.norm());  // independent: SᵀMS from numbers
        numeric_zero(Hr_sym.claim, Hr - H.block(kk, kk, H.rows() - kk, H.cols() - kk), H.norm());
        numeric_pd(Hs_sym.claim, Hs, b.Hs, at, "Hs");
        numeric_pd(Hr_sym.claim, Hr, b.Hr, at, "Hr");
        const Eigen::MatrixXd Xs =
            evaluate(time_derivative(b.Hs, bd.r(), bd.dr()), at.values) - 2 * evaluate(b.Qs, at.values);
        numeric_zero(Hs_skew.claim, Xs + Xs.transpose(), std::max(1.0, Hs.norm()));
        const Eigen::MatrixXd Xr =
            evaluate(time_derivative(b.Hr, bd.r(), bd.dr()), at.values) - 2 * evaluate(b.Qr, at.values);
        numeric_zero(Hr_skew.claim, Xr + Xr.transpose(), std::max(1.0, Hr.norm()));
        numeric_zero(Q_anti.claim, evaluate(b.Qsr, at.values) + evaluate(b.Qrs, at.values).transpose(),
                     std::max(1.0, Hs.norm()));
        // As·Ds and β of eq. (7), from the numbers of M, As and Ds alone.
        const unsigned ns_b = static_cast<unsigned>(d.blocks[i].s.size());
        const Eigen::MatrixXd Ds = evaluate(b.Ds, at.values);
        if (!d.blocks[i].rows.empty()) {
          Eigen::MatrixXd A(d.blocks[i].rows.size(), ns_b);
          for (unsigned r = 0; r < A.rows(); ++r)
            for (unsigned c = 0; c < ns_b; ++c)
              A(r, c) = evaluate(model.constraint_s(d.blocks[i].rows[r], d.blocks[i].s[c]), at.values);
          numeric_zero(ADs.claim, A * Ds, std::max(1.0, A.norm() * Ds.norm()));
        }
        // With no shape coordinates β has no columns and is zero; Eigen's solve must not see an empty system.
        if (kk > 0 && M.cols() > ns_b) {
          const Eigen::MatrixXd M1 = M.topLeftCorner(ns_b, ns_b), M2 = M.topRightCorner(ns_b, M.cols() - ns_b);
          const Eigen::MatrixXd beta = -Ds * (Ds.transpose() * M1 * Ds).ldlt().solve(Ds.transpose() * M2);
          numeric_zero(lemma1_numeric, beta - evaluate(b.beta, at.values), std::max(1.0, beta.norm()));
        }
      }
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      // Complex or infinite values (sqrt of a negative, a huge literal), a pole (GiNaC's pole_error
      // is a domain_error, not a runtime_error): the spec is at fault.
      throw SpecErrors({SpecError(model.inertia_where, fmt::format("the model does not evaluate to finite real numbers "
                                                                   "at the sample point {}: {}",
                                                                   at.describe_r(model), e.what()))});
    }
  }
  return points;
}

// Definiteness of M, Hs and Hr over the shape bounds, each block on its own (analysis/definiteness):
// refuted at the first block with a witness, not decided at the first that is neither, else proved.
struct DefinitenessVerdicts {
  Definiteness M, Hs, Hr;
};

Definiteness combine_blocks(const std::vector<Definiteness>& per_block) {
  Definiteness out;
  out.verdict = Definite::proved;
  unsigned boxes = 0;
  for (std::size_t i = 0; i < per_block.size(); ++i) {
    const Definiteness& b = per_block[i];
    boxes += b.boxes;
    const std::string label = per_block.size() > 1 ? fmt::format("block {}: ", i + 1) : "";
    if (b.verdict == Definite::refuted) {
      out = b;
      if (out.witness) out.witness->entry = label + out.witness->entry;
      return out;
    }
    if (b.verdict == Definite::not_decided && out.verdict == Definite::proved) {
      out.verdict = Definite::not_decided;
      out.undecided = label + b.undecided, out.evidence = b.evidence;
    }
  }
  if (per_block.size() == 1) {
    out.method = per_block[0].method;
  } else if (!per_block.empty()) {
    out.method = fmt::format("block by block, {} boxes in all (block 1: {})", boxes, per_block[0].method);
  }
  out.boxes = boxes;
  return out;
}

// Under --normalize, Hs is decided on the exact basis: Hs_n = R⁻ᵀ Hs R⁻¹ is congruent to it, and a
// positive definite exact Hs = DsᵀM1Ds also shows Ds of full rank, hence R invertible, on the bounds.
DefinitenessVerdicts decide_definiteness(const Model& model, const Decomposition& d, const BlockWork& work,
                                         const BlockWork* exact) {
  std::vector<Definiteness> M, Hs, Hr;
  const BlockWork& basis = exact ? *exact : work;
  const ParameterValues values(model);  // once: a formation has hundreds of blocks
  for (std::size_t i = 0; i < work.results.size(); ++i) {
    const std::vector<unsigned>& shape = d.blocks[i].r;
    M.push_back(positive_definite_on_bounds(model, shape, work.results[i].M, "M", {}, &values));
    Hs.push_back(positive_definite_on_bounds(model, shape, basis.results[i].Hs, "Hs", {}, &values));
    Hr.push_back(positive_definite_on_bounds(model, shape, basis.results[i].Hr, "Hr", {}, &values));
  }
  DefinitenessVerdicts v{combine_blocks(M), combine_blocks(Hs), combine_blocks(Hr)};
  if (exact && v.Hs.verdict == Definite::proved) v.Hs.method += " (on the exact basis Ds; congruent to Ds·R⁻¹'s)";
  return v;
}

// The definiteness verdict joined to a claim's symbolic part (symmetry, or nothing for M): refuted
// if either is, proved if both are, else not decided.
void join_definiteness(Claim& c, const Definiteness& def, bool has_symmetry) {
  const std::string method = "definiteness over the bounds: " + def.method;
  c.method = c.method.empty() ? method : c.method + "; " + method;
  c.method += "; smallest eigenvalue at sample points";
  const Verdict part = has_symmetry ? c.symbolic : Verdict::proved;
  if (part == Verdict::refuted) return;
  if (def.verdict == Definite::refuted) {
    c.symbolic = Verdict::refuted;
    c.witness = def.witness;
    return;
  }
  if (def.verdict == Definite::not_decided) {
    c.symbolic = Verdict::not_decided;
    const std::string step = "definiteness: " + def.undecided;
    c.undecided = part == Verdict::not_decided && !c.undecided.empty() ? c.undecided + "; " + step : step;
    c.evidence = c.evidence.empty() ? def.evidence : c.evidence + "; " + def.evidence;
    return;
  }
  c.symbolic = part;
}

// An indefinite M at a sample point is fatal (the paper's setting needs a Riemannian inertia
// metric); the rest are recorded with their evidence.
void record_claims(const Model& model, Decomposition& d, StructureClaims& claims,
                   const std::vector<GiNaC::exmap>& points, const DefinitenessVerdicts& definite) {
  auto& [M_sym, M_skew, ADs, H_diag, Hs_sym, Hr_sym, Hs_skew, Hr_skew, Q_anti, M_pd] = claims;
  if (!M_pd.claim.numeric)
    throw SpecErrors(
        {SpecError(model.inertia_where, "M is not positive definite: " + (M_pd.claim.failures.empty()
                                                                              ? std::string("singular at sample points")
                                                                              : M_pd.claim.failures[0]))});
  // Refuted inside the bounds (a witness, often on their edge, where no sample point lies): a refused
  // claim, as β ≠ 0 is; the analysis reports it and `generate` stops (derive_control_terms).
  join_definiteness(M_pd.claim, definite.M, false);
  for (ZeroClaim* z : claims.zero_tests()) add_evidence(z->claim, z->undecided, points);
  join_definiteness(Hs_sym.claim, definite.Hs, true);
  join_definiteness(Hr_sym.claim, definite.Hr, true);
  d.structure = {M_sym.claim, M_pd.claim, M_skew.claim, ADs.claim};
  {
    Claim c;
    c.id = "sec2_structure";
    c.statement = "M depends only on r; the constraint depends only on r and acts only on s (eq. 3)";
    c.symbolic = Verdict::proved;
    c.method = "dependency check of every entry of M and As (violations are input errors)";
    c.numeric = true;
    d.structure.insert(d.structure.begin(), c);
  }
  d.prop1 = {H_diag.claim, Hs_sym.claim, Hr_sym.claim, Hs_skew.claim, Hr_skew.claim, Q_anti.claim};
}

// Lemma 1: β = 0 iff M2ᵀDs = 0, both sides decided on their own.
void decide_lemma1(const Model& model, Decomposition& d, const BlockWork* exact, const Claim& lemma1_numeric,
                   const std::vector<GiNaC::exmap>& points) {
  // ---- Lemma 1: β = 0 iff M2ᵀDs = 0. Both sides are decided independently by exact zero tests;
  // numerically, β of eq. (7) is recomputed from M and Ds at the sample points (lemma1_numeric).
  // Each side is three-valued: proved zero, refuted by a witness (an entry provably nonzero at a
  // rational point), or not decided.
  struct Side {
    Truth zero = Truth::yes;
    std::optional<Witness> witness;
    std::string undecided;
    std::vector<ex> residuals;
    std::vector<std::string> at_values;  // entries zero only at the spec's parameter values
  };
  auto decide = [&](const matrix& m, const std::string& name, std::vector<std::string>* nonzero,
                    std::vector<std::string>* not_decided) {
    Side side;
    for (unsigned i = 0; i < m.rows(); ++i)
      for (unsigned j = 0; j < m.cols(); ++j) {
        const ZeroTest test = zero_test(m(i, j));
        if (test.verdict == ZeroVerdict::zero) continue;
        if (zero_at_parameter_values(model, m(i, j))) {
          side.at_values.push_back(fmt::format("{}[{},{}]", name, i + 1, j + 1));
          continue;
        }
        const bool listed = nonzero && nonzero->size() + not_decided->size() < 12;
        if (!listed && side.zero == Truth::no) continue;  // refuted already; nothing more to show
        const std::string entry = fmt::format("{}[{},{}]", name, i + 1, j + 1);
        const auto w = find_witness(model, m(i, j), entry);
        const std::string where =
            name == "M2ᵀDs" ? fmt::format("  (row {}, column νs{})", model.r[i].name, j + 1) : std::string();
        if (w) {
          if (side.zero != Truth::no) side.witness = w;
          side.zero = Truth::no;
          if (listed)
            nonzero->push_back(fmt::format("({})[{},{}] = {}{}; nonzero at {}: {}", name, i + 1, j + 1,
                                           to_text(m(i, j)), where, w->point, w->value));
        } else {
          const std::string why =
              test.verdict == ZeroVerdict::nonzero
                  ? "the numerator is a nonzero polynomial, but no rational point tried gives a value"
                  : test.reason;
          if (side.zero == Truth::yes) side.zero = Truth::not_decided;
          if (side.undecided.empty()) side.undecided = entry + ": " + why;
          side.residuals.push_back(m(i, j));
          if (listed)
            not_decided->push_back(
                fmt::format("({})[{},{}] = {}{}; not decided: {}", name, i + 1, j + 1, to_text(m(i, j)), where, why));
        }
      }
    return side;
  };
  // Under --normalize, M2ᵀDs_n = (M2ᵀDs)R⁻¹ and β does not depend on the basis (eq. 7), so a side
  // proved zero on the exact basis is zero for the normalised one (see the symbolic claims above).
  auto exact_zero = [&](auto entry) {
    if (!exact) return false;
    for (const BlockResult& b : exact->results) {
      const matrix& m = entry(b);
      for (unsigned r = 0; r < m.rows(); ++r)
        for (unsigned c = 0; c < m.cols(); ++c)
          if (!is_zero_exactly(m(r, c))) return false;
    }
    return true;
  };
  const Side m2 = exact_zero([](const BlockResult& b) -> const matrix& { return b.M2tDs; })
                      ? Side{}
                      : decide(d.M2tDs, "M2ᵀDs", &d.beta_nonzero, &d.beta_undecided);
  const Side beta = exact_zero([](const BlockResult& b) -> const matrix& { return b.beta; })
                        ? Side{}
                        : decide(d.beta, "β", nullptr, nullptr);
  d.beta_verdict = beta.zero;
  d.beta_zero = beta.zero == Truth::yes;
  d.beta_at_parameter_values = m2.at_values;
  d.beta_at_parameter_values.insert(d.beta_at_parameter_values.end(), beta.at_values.begin(), beta.at_values.end());
  d.lemma1 = lemma1_numeric;
  d.lemma1.at_parameter_values = d.beta_at_parameter_values;
  if (m2.zero == Truth::not_decided || beta.zero == Truth::not_decided) {
    d.lemma1.symbolic = Verdict::not_decided;
    d.lemma1.undecided = m2.zero == Truth::not_decided ? m2.undecided : beta.undecided;
    std::vector<ex> residuals = m2.residuals;
    residuals.insert(residuals.end(), beta.residuals.begin(), beta.residuals.end());
    add_evidence(d.lemma1, residuals, points);
  } else if (m2.zero == beta.zero) {
    d.lemma1.symbolic = Verdict::proved;
  } else {  // one side proved zero, the other provably nonzero at a point: the equivalence fails
    d.lemma1.symbolic = Verdict::refuted;
    d.lemma1.witness = m2.zero == Truth::no ? m2.witness : beta.witness;
    d.lemma1.failures.push_back(fmt::format("M2ᵀDs {} zero but β {} zero", m2.zero == Truth::yes ? "is" : "is not",
                                            beta.zero == Truth::yes ? "is" : "is not"));
  }
}

}  // namespace

Decomposition decompose(const Model& model, const DecompositionOptions& options) {
  Decomposition d;
  d.normalized = options.normalize;
  d.blocks = find_blocks(model);
  std::vector<SpecError> errors;
  const BlockWork work = decompose_blocks(model, d.blocks, options.normalize, errors);
  if (!errors.empty()) throw SpecErrors(errors);
  assemble(model, work.results, d);
  d.basis_degeneracy = basis_degeneracy_sets(model, d.blocks, work.results, options.zero_sets);
  // Under --normalize the claims about Ds are decided on the exact basis first (prove_symbolically).
  std::optional<BlockWork> exact;
  if (options.normalize) {
    std::vector<SpecError> none;  // the same errors as for the normalised basis: none by now
    exact = decompose_blocks(model, d.blocks, false, none);
  }
  StructureClaims claims;
  prove_symbolically(model, d, work, exact ? &*exact : nullptr, claims);
  Claim lemma1_numeric;
  lemma1_numeric.id = "lemma1";
  lemma1_numeric.statement = "β(r) = 0 iff M2ᵀ(r)Ds(r) = 0 (Lemma 1)";
  lemma1_numeric.method = "exact zero tests of M2ᵀDs and of β from eq. (7); β recomputed numerically from M, Ds";
  lemma1_numeric.numeric = true;
  lemma1_numeric.samples = options.samples;
  const std::vector<GiNaC::exmap> points = check_numerically(model, d, work, options.samples, claims, lemma1_numeric);
  record_claims(model, d, claims, points, decide_definiteness(model, d, work, exact ? &*exact : nullptr));
  decide_lemma1(model, d, exact ? &*exact : nullptr, lemma1_numeric, points);
  return d;
}

}  // namespace pcdgen
