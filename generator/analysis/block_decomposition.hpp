#pragma once
// One block of the decomposition (analysis/blocks) in its local coordinates q_b = [s_b; r_b]: M,
// the Christoffel C, the null-space basis Ds, β of eq. (7), S of eq. (6), H = diag(Hs, Hr) and Q of
// eq. (11). decompose() assembles the blocks into the global matrices and proves the claims on them.
#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "analysis/blocks.hpp"
#include "analysis/null_space_basis.hpp"
#include "analysis/zero_set.hpp"
#include "model/model.hpp"
#include "spec/diagnostic.hpp"

namespace pcdgen {

// Everything about one block, in the block's local coordinates q_b = [s_b; r_b].
struct BlockResult {
  GiNaC::matrix M, C, Ds, beta, S, Hs, Hr, Qs, Qsr, Qrs, Qr, M2tDs;
  GiNaC::ex det_M;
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

  BlockResult run(std::vector<SpecError>& errors);

  const GiNaC::matrix& H_offdiag() const { return H_offdiag_; }
  const std::vector<GiNaC::ex>& r() const { return r_; }
  const std::vector<GiNaC::ex>& dr() const { return dr_; }
  const std::vector<GiNaC::ex>& q() const { return q_; }
  const std::vector<GiNaC::ex>& dq() const { return dq_; }

  unsigned global(unsigned local) const {
    return local < block_.s.size() ? block_.s[local] : model_.ns() + block_.r[local - block_.s.size()];
  }

 private:
  std::string names() const;

  // Before the row reduction: a basis whose expansions would run for minutes (or exhaust memory)
  // is refused at the block's first constraint row, with the estimate and the limit.
  bool refuse_too_large(std::vector<SpecError>& errors) const;

  static std::string terms_text(double terms);

  static GiNaC::matrix identity(unsigned n);

  // C_ij = Σ_k Γ_ijk q̇_k with Γ_ijk = ½(∂_k M_ij + ∂_j M_ik − ∂_i M_jk), visiting only nonzero
  // entries of M and only the coordinates each entry depends on.
  GiNaC::matrix christoffel(const GiNaC::matrix& M) const;

  // Gram–Schmidt on the columns: DsᵀDs = I, as the paper assumes after eq. (7).
  static GiNaC::matrix orthonormalize(const GiNaC::matrix& D);

  const Model& model_;
  const Block& block_;
  bool normalize_;
  std::vector<GiNaC::ex> q_, dq_, r_, dr_;
  GiNaC::matrix H_offdiag_;
};

// Each block decomposed on its own; the global matrices are block-diagonal assemblies of these.
struct BlockWork {
  std::vector<BlockResult> results;
  std::vector<BlockDecomposer> decomposers;  // they refer to the blocks, which must outlive them
};

// Appends the located errors (singular M, dependent rows, a basis too large to compute).
BlockWork decompose_blocks(const Model& model, const std::vector<Block>& blocks, bool normalize,
                           std::vector<SpecError>& errors);

// For the blocks whose Ds is not proved a basis: where it loses column rank while As does not.
std::vector<ZeroSet> basis_degeneracy_sets(const Model& model, const std::vector<Block>& blocks,
                                           const std::vector<BlockResult>& results, const ZeroSetOptions& options);

}  // namespace pcdgen
