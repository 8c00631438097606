#include "analysis/parameter_uncertainty.hpp"

#include <fmt/format.h>

#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;

// The first entry of m whose derivative along θ is not proved zero: "" when every one is, else a
// description, and `refuted` set when that derivative is proved nonzero.
std::string dependence(const matrix& m, const char* what, const GiNaC::symbol& theta, const std::string& name,
                       bool& refuted) {
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j) {
      if (!m(i, j).has(theta)) continue;
      const ZeroTest z = zero_test(m(i, j).diff(theta));
      if (z.verdict == ZeroVerdict::zero) continue;
      refuted = z.verdict == ZeroVerdict::nonzero;
      return fmt::format("{} {} on the uncertain parameter '{}' ({}({}, {}))", what,
                         refuted ? "depends" : "may depend (not decided)", name, what, i, j);
    }
  return {};
}

}  // namespace

UncertaintyStructure derive_uncertainty(const Model& model, const Decomposition& d, const ControlTerms& terms) {
  UncertaintyStructure u;
  std::vector<GiNaC::symbol> theta;
  for (unsigned k = 0; k < model.parameters.size(); ++k)
    if (model.parameters[k].uncertain) {
      u.parameters.push_back(k);
      theta.push_back(model.parameters[k].name.symbol);
    }
  if (u.parameters.empty()) {
    u.reason = "no parameter is marked uncertain";
    return u;
  }
  // The argument works on the decoupled dynamics (9)-(10): β = 0 must be proved (Lemma 1).
  if (d.beta_verdict != Truth::yes) {
    u.verdict = d.beta_verdict == Truth::no ? Truth::no : Truth::not_decided;
    u.reason = std::string("the geometric phase is ") + (d.beta_verdict == Truth::no ? "not zero" : "not proved zero") +
               " (Lemma 1), so the dynamics (9)-(10) Sec. IV-D works on do not hold";
    return u;
  }
  // Sᵀ(τ0 − ∂V/∂q): the known forces the allocation compensates with the nominal values.
  matrix f0(d.S.cols(), 1);
  for (unsigned i = 0; i < d.S.rows(); ++i)
    for (unsigned j = 0; j < d.S.cols(); ++j)
      if (!d.S(i, j).is_zero()) f0(j, 0) += d.S(i, j) * (terms.tau0(i, 0) - terms.grad_V(i, 0));
  bool undecided = false;
  for (std::size_t k = 0; k < theta.size(); ++k) {
    const std::string& name = model.parameters[u.parameters[k]].name.name;
    for (const auto& [m, what] : {std::pair{&d.S, "S"}, {&terms.StB, "StB"}, {&f0, "St(tau0 - dV/dq)"}}) {
      bool refuted = false;
      const std::string problem = dependence(*m, what, theta[k], name, refuted);
      if (problem.empty()) continue;
      if (refuted) {
        u.verdict = Truth::no;
        u.reason = problem +
                   ": the controllers' decomposition or allocation would be uncertain too (Sec. IV-D "
                   "assumes the reduction is purely kinematic)";
        return u;
      }
      if (!undecided) u.reason = problem;
      undecided = true;
    }
  }
  // Affine in θ: every second derivative of every entry of Qsr vanishes identically.
  const unsigned nu = d.Qsr.rows(), nr = d.Qsr.cols();
  for (std::size_t a = 0; a < theta.size(); ++a) {
    matrix first(nu, nr);
    for (unsigned i = 0; i < nu; ++i)
      for (unsigned j = 0; j < nr; ++j) first(i, j) = d.Qsr(i, j).diff(theta[a]);
    for (std::size_t b = a; b < theta.size(); ++b)
      for (unsigned i = 0; i < nu; ++i)
        for (unsigned j = 0; j < nr; ++j) {
          if (!first(i, j).has(theta[b])) continue;
          const ZeroTest z = zero_test(first(i, j).diff(theta[b]));
          if (z.verdict == ZeroVerdict::zero) continue;
          const std::string problem =
              fmt::format("Qsr({}, {}) is {} in '{}' and '{}' (its second derivative {})", i, j,
                          z.verdict == ZeroVerdict::nonzero ? "not linear" : "perhaps not linear",
                          model.parameters[u.parameters[a]].name.name, model.parameters[u.parameters[b]].name.name,
                          z.verdict == ZeroVerdict::nonzero ? "is not zero" : "was not decided zero");
          if (z.verdict == ZeroVerdict::nonzero) {
            u.verdict = Truth::no;
            u.reason = problem;
            return u;
          }
          if (!undecided) u.reason = problem;
          undecided = true;
        }
    u.dQsr.push_back(first);
  }
  if (undecided) {
    u.dQsr.clear();
    return u;  // not decided, with the first undecided step in reason
  }
  u.verdict = Truth::yes;
  u.reason = "Qsr is affine in the uncertain parameters, which S, StB and St(tau0 - dV/dq) do not depend on";
  return u;
}

UncertaintyStructure analyse_uncertainty(const Model& model, const Decomposition& d) {
  UncertaintyStructure none;
  for (unsigned k = 0; k < model.parameters.size(); ++k)
    if (model.parameters[k].uncertain) none.parameters.push_back(k);
  if (none.parameters.empty()) {
    none.reason = "no parameter is marked uncertain";
    return none;
  }
  try {
    return derive_uncertainty(model, d, derive_control_terms(model, d));
  } catch (const SpecErrors& e) {
    none.reason = std::string("no controllers to make robust: ") + e.errors().front().what();
    return none;
  }
}

}  // namespace pcdgen
