#pragma once
// The passive configuration decomposition of Sec. III: Ds (null space of the constraint on s),
// the geometric phase β (eq. 7) with Lemma 1, S (eq. 6), Hs, Hr, Qs, Qsr, Qrs, Qr (eq. 11), the
// Christoffel Coriolis matrix C, and every claim of Sec. II and Prop. 1, proved with exact zero
// tests and re-checked numerically at sample points. Computed block by block (analysis/blocks).
#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

#include "analysis/blocks.hpp"
#include "analysis/claim.hpp"
#include "analysis/null_space_basis.hpp"
#include "analysis/witness.hpp"
#include "analysis/zero_set.hpp"
#include "model/model.hpp"

namespace pcdgen {

struct DecompositionOptions {
  bool normalize = false;    // orthonormal Ds (DsᵀDs = I), as the paper assumes after eq. (7)
  int samples = 8;           // numeric sample points per check
  ZeroSetOptions zero_sets;  // for the basis-degeneracy set
};

struct Decomposition {
  std::vector<Block> blocks;
  std::vector<std::vector<unsigned>> nu_columns;  // per block: its columns of Ds, Hs (its νs)
  bool normalized = false;
  GiNaC::matrix C, Ds, beta, S, Hs, Hr, Qs, Qsr, Qrs, Qr;
  GiNaC::matrix M2tDs;                      // Lemma 1's test matrix M2ᵀDs (r x νs)
  std::vector<GiNaC::ex> det_M;             // det of each block of M (degenerate where it vanishes)
  std::vector<Claim> structure;             // Sec. II
  Truth beta_verdict = Truth::not_decided;  // β = 0: yes (proved), no (an entry of M2ᵀDs with a witness), not decided
  bool beta_zero() const { return beta_verdict == Truth::yes; }  // Lemma 1's verdict: β = 0 proved
  std::vector<Finding> beta_nonzero;    // entries of M2ᵀDs proved nonzero, each with its witness (at most 12)
  std::vector<Finding> beta_undecided;  // entries of M2ᵀDs neither proved zero nor refuted, with the reason
  // Entries of M2ᵀDs (and β) zero only at the spec's exact parameter values: β = 0 for this robot.
  std::vector<std::string> beta_at_parameter_values;
  Claim lemma1;  // β = 0 ⇔ M2ᵀDs = 0, both sides evaluated
  std::vector<Claim> prop1;
  // Per block: where its Ds is proved a basis (analysis/null_space_basis.hpp), and for blocks where
  // that is not proved, the basis-degeneracy set: where Ds loses column rank although As keeps full
  // row rank (the constraint's own rank-drop set saturated away).
  std::vector<BasisValidity> basis_validity;
  std::vector<std::string> basis_reason;
  std::vector<ZeroSet> basis_degeneracy;
  // yes when every block's Ds is proved a basis on the bounds (or its degeneracy set has no real
  // point there), no when a degeneracy component reaches into the bounds, else not decided.
  Truth basis_valid() const;
  Truth structure_ok() const;
  Truth prop1_holds() const;
  // Theorems 2 and 3 apply: β = 0, M positive definite on the bounds, and Prop. 1 (Hs, Hr positive
  // definite on the bounds among them). `why` names the refuted or undecided part.
  Truth theorems_2_3_apply(std::string* why = nullptr) const;
};

// Throws SpecErrors (file:line:col) for the fatal cases of the paper's setting: dependent
// constraint rows, an empty null space, a singular or indefinite M at a sample point. M not
// positive definite at a rational point inside the bounds (often on their edge, where no sample
// lies) is the claim M_positive_definite refuted, which `generate` refuses (derive_control_terms).
Decomposition decompose(const Model& model, const DecompositionOptions& options = {});

}  // namespace pcdgen
