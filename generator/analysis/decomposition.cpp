#include "analysis/decomposition.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <new>
#include <optional>

#include "analysis/block_decomposition.hpp"
#include "analysis/definiteness.hpp"
#include "analysis/lemma1.hpp"
#include "analysis/numeric.hpp"
#include "analysis/witness.hpp"
#include "spec/diagnostic.hpp"
#include "symbolic/linear_algebra.hpp"
#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;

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

Truth Decomposition::structure_ok() const { return all_hold(structure); }

Truth Decomposition::prop1_holds() const { return all_hold(prop1); }

Truth Decomposition::theorems_2_3_apply(std::string* why) const {
  std::string refuted, undecided;
  auto add = [](std::string& list, const std::string& item) { list += (list.empty() ? "" : "; ") + item; };
  if (beta_verdict == Truth::no)
    add(refuted,
        "β ≠ 0 (Lemma 1)" + (beta_nonzero.empty() ? std::string() : ": " + finding_text(beta_nonzero.front())));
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
