#pragma once
// The passive configuration decomposition of Sec. III: Ds (null space of the constraint on s),
// the geometric phase β (eq. 7) with Lemma 1, S (eq. 6), Hs, Hr, Qs, Qsr, Qrs, Qr (eq. 11), the
// Christoffel Coriolis matrix C, and every claim of Sec. II and Prop. 1, proved with exact zero
// tests and re-checked numerically at sample points. Computed block by block (analysis/blocks).
#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "analysis/blocks.hpp"
#include "analysis/null_space_basis.hpp"
#include "analysis/zero_set.hpp"
#include "model/model.hpp"

namespace pcdgen {

// One claim, proved symbolically and/or checked at sample points.
struct Claim {
  std::string id;         // machine name, e.g. "Hs_spd"
  std::string statement;  // e.g. "Hs is symmetric positive definite"
  std::string symbolic;   // "proved" | "refuted" | "not attempted"
  std::string method;     // how: "exact zero test of Hs - Hsᵀ", ...
  bool numeric = false;   // held at every sample point
  int samples = 0;
  double residual = 0;                // worst numeric residual (or -min eigenvalue for definiteness)
  std::vector<std::string> failures;  // the entries or points where it fails
  bool holds() const { return symbolic != "refuted" && numeric && failures.empty(); }
};

struct DecompositionOptions {
  bool normalize = false;  // orthonormal Ds (DsᵀDs = I), as the paper assumes after eq. (7)
  int samples = 8;         // numeric sample points per check
};

struct Decomposition {
  std::vector<Block> blocks;
  bool normalized = false;
  GiNaC::matrix C, Ds, beta, S, Hs, Hr, Qs, Qsr, Qrs, Qr;
  GiNaC::matrix M2tDs;                    // Lemma 1's test matrix M2ᵀDs (r x νs)
  std::vector<GiNaC::ex> det_M;           // det of each block of M (degenerate where it vanishes)
  std::vector<Claim> structure;           // Sec. II
  bool beta_zero = false;                 // Lemma 1 verdict
  std::vector<std::string> beta_nonzero;  // nonzero entries of M2ᵀDs when β ≠ 0
  Claim lemma1;                           // β = 0 ⇔ M2ᵀDs = 0, both sides evaluated
  std::vector<Claim> prop1;
  // Per block: where its Ds is proved a basis (analysis/null_space_basis.hpp), and for blocks where
  // that is not proved, the basis-degeneracy set: where Ds loses column rank although As keeps full
  // row rank (the constraint's own rank-drop set saturated away).
  std::vector<BasisValidity> basis_validity;
  std::vector<std::string> basis_reason;
  std::vector<ZeroSet> basis_degeneracy;
  // "yes" when every block's Ds is proved a basis on the bounds (or its degeneracy set has no real
  // point there), "no" when a degeneracy component reaches into the bounds, else "not decided".
  std::string basis_valid() const;
  bool structure_ok() const;
  bool prop1_holds() const;
};

// Throws SpecErrors (file:line:col) for the fatal cases of the paper's setting: dependent
// constraint rows, an empty null space, a singular or indefinite M.
Decomposition decompose(const Model& model, const DecompositionOptions& options = {});

}  // namespace pcdgen
