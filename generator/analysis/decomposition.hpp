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
#include "analysis/null_space_basis.hpp"
#include "analysis/witness.hpp"
#include "analysis/zero_set.hpp"
#include "model/model.hpp"

namespace pcdgen {

// The exact part of a claim. `refuted` only with a witness (a point where the residual is provably
// nonzero); a zero test that cannot decide and finds no witness gives `not_decided`, never `refuted`.
enum class Verdict { proved, refuted, not_decided, not_attempted };
const char* verdict_text(Verdict v);  // "proved", "refuted", "not decided", "not attempted"

// Whether a claim (or a conjunction of claims) holds: three-valued, "no" only with a witness.
enum class Truth { yes, no, not_decided };
const char* truth_text(Truth t);  // "yes", "no", "not decided"

// One claim, proved symbolically and/or checked at sample points.
struct Claim {
  std::string id;         // machine name, e.g. "Hs_spd"
  std::string statement;  // e.g. "Hs is symmetric positive definite"
  Verdict symbolic = Verdict::not_attempted;
  std::string method;    // how: "exact zero test of Hs - Hsᵀ", ...
  bool numeric = false;  // held at every sample point
  int samples = 0;
  double residual = 0;                // worst numeric residual (or -min eigenvalue for definiteness)
  std::vector<std::string> failures;  // the entries or points where it fails (or is not decided)
  std::optional<Witness> witness;     // when refuted: the entry, the point and the nonzero value
  std::string undecided;              // when not decided: the step that could not decide
  std::string evidence;               // when not decided: largest |residual| at the sample points, 50 digits
  // Entries proved zero only at the spec's exact parameter values (fixed_parameter_values), not for
  // every value: the claim holds for this robot; empty when it holds for all parameter values.
  std::vector<std::string> at_parameter_values;
  // no: refuted (with a witness). not decided: the exact test could not decide, or a numeric check
  // failed in double precision (no exact witness). yes: proved, or (not attempted) the numeric
  // check its method names passed at every sample point.
  Truth holds() const;
};

// Conjunction: no if any is no, else not decided if any is not decided, else yes.
Truth all_hold(const std::vector<Claim>& claims);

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
  bool beta_zero = false;                   // Lemma 1 verdict: β = 0 proved (false when refuted or not decided)
  Truth beta_verdict = Truth::not_decided;  // β = 0: yes (proved), no (an entry of M2ᵀDs with a witness), not decided
  std::vector<std::string> beta_nonzero;    // entries of M2ᵀDs proved nonzero, each with its witness
  std::vector<std::string> beta_undecided;  // entries of M2ᵀDs neither proved zero nor refuted, with the reason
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

// The exact part of the claim "every entry of m is zero", added to `claim` (which starts as proved):
// an entry not zero for all parameter values may be zero at the spec's exact values (listed in
// claim.at_parameter_values); refuted at the first entry with a witness (find_witness, at those
// values), otherwise not decided where an entry is neither proved zero nor refuted; such entries
// are appended to `undecided`. Every zero claim of decompose() is decided this way.
void check_zero_entries(const Model& model, const GiNaC::matrix& m, const std::string& matrix_name, Claim& claim,
                        std::vector<GiNaC::ex>& undecided);
// For a claim not decided: the largest |residual| of `residuals` at `points`, 50 digits, as its evidence.
void add_evidence(Claim& claim, const std::vector<GiNaC::ex>& residuals, const std::vector<GiNaC::exmap>& points);

// Throws SpecErrors (file:line:col) for the fatal cases of the paper's setting: dependent
// constraint rows, an empty null space, a singular or indefinite M at a sample point. M not
// positive definite at a rational point inside the bounds (often on their edge, where no sample
// lies) is the claim M_positive_definite refuted, which `generate` refuses (derive_control_terms).
Decomposition decompose(const Model& model, const DecompositionOptions& options = {});

}  // namespace pcdgen
