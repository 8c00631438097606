// D-optimal PBSC switching set: maximise log det Uᵀ(Σ_σ K Ds(r_σ) Ds(r_σ)ᵀ K)U over r_σ in the
// shape bounds. The gradient is exact: ∂/∂r_σⱼ log det A = 2 tr(W_σᵀ A⁻¹ V_σⱼ) with
// W_σ = UᵀK Ds(r_σ) and V_σⱼ = UᵀK ∂Ds/∂rⱼ(r_σ), ∂Ds/∂rⱼ differentiated by GiNaC. Ds and ∂Ds/∂rⱼ
// are used by their nonzeros, so a formation's gradient costs O(robots) per coordinate.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/gramian.hpp"
#include "analysis/numeric.hpp"
#include "design/d_optimal.hpp"
#include "design/design.hpp"

namespace pcdgen {

namespace {

struct SwitchingObjective {
  const ExcitationWeight& weight;
  const DsField& Ds;
  unsigned nr, points;
  Eigen::MatrixXd UK;  // UᵀK, formed once

  Eigen::MatrixXd gramian(const double* x) const {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(weight.U.cols(), weight.U.cols());
    for (unsigned s = 0; s < points; ++s) {
      const Eigen::MatrixXd W = UK * Ds.sparse_value(Eigen::Map<const Eigen::VectorXd>(x + s * nr, nr));
      A += W * W.transpose();
    }
    return A;
  }
  bool value(const double* x, double& f) const {
    const LogDet l = log_det(gramian(x));
    f = -l.value;
    return l.defined;
  }
  // tr(W_σᵀ A⁻¹ V_σⱼ) = tr(M_σ ∂Ds/∂rⱼ) with M_σ = W_σᵀ A⁻¹ UK: one dense product per σ, then
  // only the nonzeros of each ∂Ds/∂rⱼ.
  bool gradient(const double* x, double* g) const {
    const LogDet l = log_det(gramian(x));
    if (!l.defined) return false;
    for (unsigned s = 0; s < points; ++s) {
      const Eigen::Map<const Eigen::VectorXd> r(x + s * nr, nr);
      const Eigen::MatrixXd W = UK * Ds.sparse_value(r);
      const Eigen::MatrixXd M = (l.A_inverse * W).transpose() * UK;  // A⁻¹ is symmetric
      for (unsigned j = 0; j < nr; ++j) g[s * nr + j] = -2 * trace_of_product(M, Ds.sparse_derivative(r, j));
    }
    return true;
  }
};

}  // namespace

SwitchingDesign design_switching_set(const Model& model, const Decomposition& d, const DesignOptions& options) {
  SwitchingDesign out;
  const unsigned nr = model.nr();
  const std::vector<Eigen::VectorXd> hand = spec_switching_points(model);
  out.hand_given = !hand.empty();
  int points = options.points > 0        ? options.points
               : model.design.points > 0 ? model.design.points
                                         : static_cast<int>(hand.size());
  if (!model.control.present || model.control.phi_s.is_zero()) {
    out.reason = "the spec has no navigation potential ϕs";
    return out;
  }
  if (nr == 0) {
    out.reason = "the system has no shape coordinates to switch";
    return out;
  }
  const ExcitationWeight weight = excitation_weight(model, pbsc_values(model));
  out.dimension = static_cast<unsigned>(weight.U.cols());
  const unsigned columns = d.Ds.cols();
  const int needed = static_cast<int>((out.dimension + columns - 1) / std::max(1u, columns));
  if (points == 0) points = std::max(2, needed);
  if (points < needed) {
    out.reason = fmt::format(
        "{} switching configurations cannot excite {} directions with {} column(s) of Ds each; "
        "at least {} are needed",
        points, out.dimension, columns, needed);
    return out;
  }
  std::vector<double> lower, upper;
  for (unsigned i = 0; i < nr; ++i) {
    if (!model.r_bounded[i] && !model.r_is_angle[i]) {
      out.reason =
          fmt::format("shape coordinate '{}' has no bounds to design within: add bounds: {{{}: [lower, upper]}}",
                      model.r[i].name, model.r[i].name);
      return out;
    }
    lower.push_back(model.r_bounds[i].first);
    upper.push_back(model.r_bounds[i].second);
  }
  const DsField Ds(model, d);
  const SwitchingObjective objective{weight, Ds, nr, static_cast<unsigned>(points), weight.U.transpose() * weight.K};

  NonlinearProgram program;
  for (int s = 0; s < points; ++s) program.x_lower.insert(program.x_lower.end(), lower.begin(), lower.end());
  for (int s = 0; s < points; ++s) program.x_upper.insert(program.x_upper.end(), upper.begin(), upper.end());
  program.objective = [&](const double* x, double& f) { return objective.value(x, f); };
  program.gradient = [&](const double* x, double* g) { return objective.gradient(x, g); };

  std::vector<std::vector<double>> given;
  if (static_cast<int>(hand.size()) == points) {
    std::vector<double> x;
    for (const auto& r : hand) x.insert(x.end(), r.data(), r.data() + nr);
    given.push_back(x);
  }
  {  // spread evenly along every coordinate's range
    std::vector<double> x;
    for (int s = 0; s < points; ++s)
      for (unsigned i = 0; i < nr; ++i) x.push_back(lower[i] + (upper[i] - lower[i]) * (s + 0.5) / points);
    given.push_back(x);
  }
  std::vector<std::pair<std::vector<double>, double>> optima;
  const std::vector<double> best =
      best_local_optimum(program, starting_points(program.x_lower, program.x_upper, given, options.starts), options.nlp,
                         out.solver, &optima);
  if (best.empty()) {
    out.reason = no_optimum_reason(out.solver, "every starting point gives a singular Gramian");
    return out;
  }
  out.evaluated = true;
  // A set is the same whatever the order of its points: sorted, then compared.
  auto as_set = [&](const std::vector<double>& x) {
    std::vector<Eigen::VectorXd> set;
    for (int s = 0; s < points; ++s) set.push_back(Eigen::Map<const Eigen::VectorXd>(x.data() + s * nr, nr));
    std::sort(set.begin(), set.end(), [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      return std::lexicographical_compare(a.data(), a.data() + a.size(), b.data(), b.data() + b.size());
    });
    return set;
  };
  out.points = as_set(best);
  // The distinct local optima, best first (the design itself), ties in the order of the starts.
  std::stable_sort(optima.begin(), optima.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  auto same = [&](const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b) {
    for (std::size_t s = 0; s < a.size(); ++s)
      for (unsigned i = 0; i < nr; ++i)
        if (std::abs(a[s](i) - b[s](i)) > 1e-4 * std::max(1.0, upper[i] - lower[i])) return false;
    return true;
  };
  out.candidates.push_back(out.points);
  for (const auto& [x, f] : optima) {
    const std::vector<Eigen::VectorXd> set = as_set(x);
    if (std::none_of(out.candidates.begin(), out.candidates.end(), [&](const auto& c) { return same(c, set); }))
      out.candidates.push_back(set);
  }
  auto assess = [&](const std::vector<Eigen::VectorXd>& set, double& log_det_out, double& margin_out) {
    const Eigen::MatrixXd G = excitation_gramian(weight, Ds, set);
    const LogDet l = log_det(weight.U.transpose() * G * weight.U);
    log_det_out = l.defined ? l.value : -1e300;
    const GramianMargin m = margin_on_range(weight.U, G);
    margin_out = m.margin;
    return m.full_rank;
  };
  out.separated = assess(out.points, out.log_det, out.margin);
  for (const auto& set : out.candidates) {
    double l = 0, m = 0;
    assess(set, l, m);
    out.candidate_log_dets.push_back(l);
  }
  if (out.hand_given) assess(hand, out.hand_log_det, out.hand_margin);
  return out;
}

}  // namespace pcdgen
