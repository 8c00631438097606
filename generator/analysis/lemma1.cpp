#include "analysis/lemma1.hpp"

#include <fmt/format.h>

#include <optional>
#include <string>
#include <utility>

#include "symbolic/simplify.hpp"

namespace pcdgen {

using GiNaC::ex;
using GiNaC::matrix;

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
  // `labelled`: the rows are the shape coordinates and the columns the νs (M2ᵀDs), named in findings.
  auto decide = [&](const matrix& m, const std::string& name, bool labelled, std::vector<Finding>* nonzero,
                    std::vector<Finding>* not_decided) {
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
        Finding f{name, i, j, m(i, j), {}, {}, find_witness(model, m(i, j), entry), {}};
        if (labelled) f.row_name = model.r[i].name, f.column_name = fmt::format("νs{}", j + 1);
        if (f.witness) {
          if (side.zero != Truth::no) side.witness = f.witness;
          side.zero = Truth::no;
          if (listed) nonzero->push_back(std::move(f));
        } else {
          f.reason = test.verdict == ZeroVerdict::nonzero
                         ? "the numerator is a nonzero polynomial, but no rational point tried gives a value"
                         : test.reason;
          if (side.zero == Truth::yes) side.zero = Truth::not_decided;
          if (side.undecided.empty()) side.undecided = entry + ": " + f.reason;
          side.residuals.push_back(m(i, j));
          if (listed) not_decided->push_back(std::move(f));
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
                      : decide(d.M2tDs, "M2ᵀDs", true, &d.beta_nonzero, &d.beta_undecided);
  const Side beta = exact_zero([](const BlockResult& b) -> const matrix& { return b.beta; })
                        ? Side{}
                        : decide(d.beta, "β", false, nullptr, nullptr);
  d.beta_verdict = beta.zero;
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

}  // namespace pcdgen
