// D-optimal PBVC profile gains (condition 23 made quantitative): maximise log det of
// Uᵀ Ḡ U, Ḡ = (1/N) Σₖ K Ds(r_o(tₖ; g)) Ds(r_o(tₖ; g))ᵀ K over the window, for the gains g the
// spec lists under design.vary, keeping r_o(tₖ; g) inside the bounds of every bounded non-angle
// shape coordinate. Exact gradient by the chain rule through ∂Ds/∂r and ∂r_o/∂g (both GiNaC).
#include <fmt/format.h>

#include "analysis/compiled_expression.hpp"
#include "analysis/gramian.hpp"
#include "design/d_optimal.hpp"
#include "design/design.hpp"

namespace pcdgen {
namespace {

struct ProfileObjective {
  const ExcitationWeight& weight;
  const DsField& Ds;
  unsigned nr, nv;
  std::vector<double> times;
  std::vector<CompiledExpression> ro;                // r_o,i(t, g)
  std::vector<std::vector<CompiledExpression>> dro;  // ∂r_o,i/∂g_j (t, g)
  Eigen::MatrixXd UK;                                // UᵀK, formed once

  // r_o(tₖ) and ∂r_o/∂g (nr x nv) at node k.
  void shape(const double* g, std::size_t k, Eigen::VectorXd& r, Eigen::MatrixXd* J) const {
    std::vector<double> args(1 + nv);
    args[0] = times[k];
    std::copy(g, g + nv, args.begin() + 1);
    r.resize(nr);
    for (unsigned i = 0; i < nr; ++i) r(i) = ro[i](args.data());
    if (J) {
      J->resize(nr, nv);
      for (unsigned i = 0; i < nr; ++i)
        for (unsigned j = 0; j < nv; ++j) (*J)(i, j) = dro[i][j](args.data());
    }
  }
  Eigen::MatrixXd gramian(const double* g) const {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(weight.U.cols(), weight.U.cols());
    Eigen::VectorXd r;
    for (std::size_t k = 0; k < times.size(); ++k) {
      shape(g, k, r, nullptr);
      const Eigen::MatrixXd W = UK * Ds.sparse_value(r);
      A += W * W.transpose();
    }
    return A / static_cast<double>(times.size());
  }
  bool value(const double* g, double& f) const {
    const LogDet l = log_det(gramian(g));
    f = -l.value;
    return l.defined;
  }
  // d/dg_j log det A = (1/N) Σₖ Σᵢ 2 tr(Wₖᵀ A⁻¹ UK ∂Ds/∂rᵢ) ∂r_o,i/∂g_j, the trace taken over the
  // nonzeros of ∂Ds/∂rᵢ with Mₖ = Wₖᵀ A⁻¹ UK formed once per node (d_optimal.hpp).
  bool gradient(const double* g, double* grad) const {
    const LogDet l = log_det(gramian(g));
    if (!l.defined) return false;
    std::fill(grad, grad + nv, 0.0);
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    for (std::size_t k = 0; k < times.size(); ++k) {
      shape(g, k, r, &J);
      const Eigen::MatrixXd M = (l.A_inverse * (UK * Ds.sparse_value(r))).transpose() * UK;
      for (unsigned i = 0; i < nr; ++i) {
        const double t = trace_of_product(M, Ds.sparse_derivative(r, i));
        for (unsigned j = 0; j < nv; ++j) grad[j] -= 2 * t * J(i, j) / static_cast<double>(times.size());
      }
    }
    return true;
  }
};

}  // namespace

ProfileDesign design_profile(const Model& model, const Decomposition& d, const DesignOptions& options) {
  ProfileDesign out;
  const unsigned nr = model.nr();
  const auto& vary = model.design.vary;
  if (vary.empty()) {
    out.reason = "the spec's design block varies no profile gains (design.vary)";
    return out;
  }
  if (model.control.pbvc_profile.empty() || model.control.phi_s.is_zero()) {
    out.reason = "the spec has no PBVC profile or no navigation potential ϕs";
    return out;
  }
  out.window = options.window > 0        ? options.window
               : model.design.window > 0 ? model.design.window
                                         : model.simulation.t_final;
  const unsigned nv = static_cast<unsigned>(vary.size());
  const ExcitationWeight weight = excitation_weight(model, pbvc_values(model));
  const DsField Ds(model, d);
  ProfileObjective objective{weight, Ds, nr, nv, {}, {}, {}, weight.U.transpose() * weight.K};
  for (int k = 0; k < kProfileSamples; ++k) objective.times.push_back(k * out.window / kProfileSamples);

  // r_o with every other parameter and gain at its PBVC value, as a function of (t, g).
  GiNaC::exmap fixed = pbvc_values(model);
  std::vector<GiNaC::symbol> args{model.time};
  for (const auto& v : vary) {
    fixed.erase(v.symbol);
    args.push_back(v.symbol);
    out.names.push_back(v.name);
    out.lower.push_back(v.lower);
    out.upper.push_back(v.upper);
    out.hand_values.push_back(v.value);
  }
  objective.dro.resize(nr);
  for (unsigned i = 0; i < nr; ++i) {
    const GiNaC::ex e = model.control.pbvc_profile[i].subs(fixed);
    objective.ro.emplace_back(e, args);
    for (const auto& v : vary) objective.dro[i].emplace_back(e.diff(v.symbol), args);
  }

  NonlinearProgram program;
  program.x_lower = out.lower;
  program.x_upper = out.upper;
  program.objective = [&](const double* g, double& f) { return objective.value(g, f); };
  program.gradient = [&](const double* g, double* grad) { return objective.gradient(g, grad); };
  // r_o(tₖ) within the bounds of bounded, non-angle shape coordinates (angles wrap).
  std::vector<unsigned> kept;
  for (unsigned i = 0; i < nr; ++i)
    if (model.r_bounded[i] && !model.r_is_angle[i]) kept.push_back(i);
  const std::size_t N = objective.times.size();
  for (std::size_t k = 0; k < N; ++k)
    for (unsigned i : kept) {
      program.g_lower.push_back(model.r_bounds[i].first);
      program.g_upper.push_back(model.r_bounds[i].second);
    }
  program.constraints = [&](const double* g, double* c) {
    Eigen::VectorXd r;
    for (std::size_t k = 0; k < N; ++k) {
      objective.shape(g, k, r, nullptr);
      for (std::size_t a = 0; a < kept.size(); ++a) c[k * kept.size() + a] = r(kept[a]);
    }
    return true;
  };
  program.constraint_jacobian = [&](const double* g, double* jac) {
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    for (std::size_t k = 0; k < N; ++k) {
      objective.shape(g, k, r, &J);
      for (std::size_t a = 0; a < kept.size(); ++a)
        for (unsigned j = 0; j < nv; ++j) jac[(k * kept.size() + a) * nv + j] = J(kept[a], j);
    }
    return true;
  };

  auto assess = [&](const std::vector<double>& g, double& log_det_out, double& margin_out) {
    const Eigen::MatrixXd A = objective.gramian(g.data());
    const LogDet l = log_det(A);
    log_det_out = l.defined ? l.value : -1e300;
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(A.rows(), A.cols());
    const GramianMargin m = margin_on_range(I, A);
    margin_out = m.margin;
    return m.full_rank;
  };
  assess(out.hand_values, out.hand_log_det, out.hand_margin);

  const std::vector<double> best = best_local_optimum(
      program, starting_points(out.lower, out.upper, {out.hand_values}, options.starts), options.nlp, out.solver);
  if (best.empty()) {
    out.reason = no_optimum_reason(out.solver, "every starting point leaves a direction of S unexcited");
    return out;
  }
  out.evaluated = true;
  out.values = best;
  out.excited = assess(best, out.log_det, out.margin);
  return out;
}

}  // namespace pcdgen
