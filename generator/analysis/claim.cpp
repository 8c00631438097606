#include "analysis/claim.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {

using GiNaC::ex;
using GiNaC::matrix;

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

std::string finding_text(const Finding& f) {
  const std::string where =
      f.row_name.empty() ? std::string() : fmt::format("  (row {}, column {})", f.row_name, f.column_name);
  const std::string entry =
      fmt::format("({})[{},{}] = {}{}", f.matrix, f.row + 1, f.column + 1, to_text(f.value), where);
  return f.witness ? fmt::format("{}; nonzero at {}: {}", entry, f.witness->point, f.witness->value)
                   : fmt::format("{}; not decided: {}", entry, f.reason);
}

std::vector<std::string> finding_texts(const std::vector<Finding>& findings) {
  std::vector<std::string> out;
  for (const auto& f : findings) out.push_back(finding_text(f));
  return out;
}

}  // namespace pcdgen
