#pragma once
// The claims the analysis makes (proved, refuted with a witness, or not decided with its evidence)
// and the findings behind them: the entries of a matrix that a claim needs zero but that are not
// proved zero, as data (matrix, row, column, value, witness or reason) that each report renders.
#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

#include "analysis/witness.hpp"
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

// One entry of a matrix that should be zero and is not proved zero: provably nonzero at the
// witness's point, or (no witness) not decided, with the step that could not decide.
struct Finding {
  std::string matrix;              // display name, e.g. "M2ᵀDs"
  unsigned row = 0, column = 0;    // 0-based
  GiNaC::ex value;                 // the entry
  std::string row_name;            // what the row stands for (M2ᵀDs: a shape coordinate), or empty
  std::string column_name;         // what the column stands for (M2ᵀDs: "νs1"), or empty
  std::optional<Witness> witness;  // nonzero there
  std::string reason;              // without a witness: why not decided
};
// "(M2ᵀDs)[1,1] = cos(theta)*a  (row theta, column νs1); nonzero at theta: …: 6/25" (1-based).
std::string finding_text(const Finding& f);
std::vector<std::string> finding_texts(const std::vector<Finding>& findings);

// Zero at the spec's exact parameter values although not for every value (m_a·l_a = m_c·l_c).
bool zero_at_parameter_values(const Model& model, const GiNaC::ex& e);

// The exact part of the claim "every entry of m is zero", added to `claim` (which starts as proved):
// an entry not zero for all parameter values may be zero at the spec's exact values (listed in
// claim.at_parameter_values); refuted at the first entry with a witness (find_witness, at those
// values), otherwise not decided where an entry is neither proved zero nor refuted; such entries
// are appended to `undecided`. Every zero claim of decompose() is decided this way.
void check_zero_entries(const Model& model, const GiNaC::matrix& m, const std::string& matrix_name, Claim& claim,
                        std::vector<GiNaC::ex>& undecided);
// For a claim not decided: the largest |residual| of `residuals` at `points`, 50 digits, as its evidence.
void add_evidence(Claim& claim, const std::vector<GiNaC::ex>& residuals, const std::vector<GiNaC::exmap>& points);

}  // namespace pcdgen
