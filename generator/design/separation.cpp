// Theorem 3's switching-manifold separation (28), measured. G_σ = {s : Ds(r_σ)ᵀ∇ϕs(s) = 0}
// (eq. 26). For each σ we solve, in epigraph form,
//     min t  over s, t, y_σ' (σ' ≠ σ)
//     s.t. Ds(r_σ)ᵀ∇ϕs(s) = 0,  δo ≤ ϕs(s) ≤ ϕs(s0),
//          Ds(r_σ')ᵀ∇ϕs(y_σ') = 0,  |s − y_σ'|² ≤ t²,
// whose value is min over s ∈ G_σ outside L_δo of max_σ' dist(s, G_σ'): the distance the robot
// is guaranteed to travel after a switch (Lemma 2's D). Ipopt finds local minima, so several
// starts per σ are taken and the smallest value kept; it is an estimate from above of the true
// minimum, not a certificate.
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

#include "analysis/compiled_expression.hpp"
#include "analysis/gramian.hpp"
#include "analysis/numeric.hpp"
#include "design/design.hpp"

namespace pcdgen {
namespace {

// ϕs, ∇ϕs, ∇²ϕs and the third derivatives ∇²(∂ⱼϕs) as compiled functions of s.
struct Potential {
  unsigned ns;
  CompiledExpression phi;
  CompiledMatrix grad, hess;
  std::vector<CompiledMatrix> third;  // ∂/∂sⱼ ∇²ϕs, one per j
  // Σⱼ wⱼ ∇²(∂ⱼϕs)(s): the curvature of the manifold constraint wᵀ∇ϕs.
  Eigen::MatrixXd contracted_third(const double* s, const Eigen::VectorXd& w) const {
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(ns, ns), T(ns, ns);
    for (unsigned j = 0; j < ns; ++j) {
      if (w(j) == 0) continue;
      third[j].evaluate(s, T.data());
      out += w(j) * T;
    }
    return out;
  }
  double value(const double* s) const { return phi(s); }
  Eigen::VectorXd gradient(const double* s) const {
    Eigen::VectorXd g(ns);
    grad.evaluate(s, g.data());
    return g;
  }
  Eigen::MatrixXd hessian(const double* s) const {
    Eigen::MatrixXd H(ns, ns);
    hess.evaluate(s, H.data());
    return H;
  }
};

Eigen::MatrixXd pseudo_inverse(const Eigen::MatrixXd& A) {
  return A.completeOrthogonalDecomposition().pseudoInverse();
}

}  // namespace

SeparationDistance separation_distance(const Model& model, const Decomposition& d, const ControlTerms& terms,
                                       const std::vector<Eigen::VectorXd>& points, const DesignOptions& options) {
  SeparationDistance out;
  const unsigned ns = model.ns();
  const std::size_t P = points.size();
  if (!model.control.present || model.control.phi_s.is_zero()) {
    out.reason = "the spec has no navigation potential ϕs";
    return out;
  }
  if (P < 2) {
    out.reason = "a switching set needs at least two configurations to be separated";
    return out;
  }
  out.delta_o = options.delta_o >= 0 ? options.delta_o : terms.stop_phi_pbsc.value_or(-1);
  if (out.delta_o <= 0) {
    out.reason = "no level δo: give control.pbsc.stop.phi in the spec or --delta-o";
    return out;
  }
  const GiNaC::exmap at = pbsc_values(model);
  std::vector<GiNaC::symbol> s_symbols;
  for (const auto& c : model.s) s_symbols.push_back(c.symbol);
  const GiNaC::matrix hess = GiNaC::ex_to<GiNaC::matrix>(terms.hess_phi.subs(at).evalm());
  Potential phi{ns, CompiledExpression(model.control.phi_s.subs(at), s_symbols),
                CompiledMatrix(GiNaC::ex_to<GiNaC::matrix>(terms.grad_phi.subs(at).evalm()), s_symbols),
                CompiledMatrix(hess, s_symbols), {}};
  for (const auto& sj : s_symbols) phi.third.emplace_back(GiNaC::ex_to<GiNaC::matrix>(hess.diff(sj)), s_symbols);

  // A minimiser of ϕs to linearise the manifolds at (s_d; for formations, the formation nearest s0).
  Eigen::VectorXd s0(ns), s_ref(ns);
  for (unsigned i = 0; i < ns; ++i) s0(i) = evaluate(model.simulation.q0[i], at);
  bool target = true;
  for (unsigned i = 0; i < ns; ++i) target &= model.control.target_given[i];
  for (unsigned i = 0; i < ns; ++i) s_ref(i) = target ? evaluate(model.control.target[i], at) : s0(i);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd g = phi.gradient(s_ref.data());
    if (g.norm() < 1e-13) break;
    s_ref -= pseudo_inverse(phi.hessian(s_ref.data())) * g;
  }
  out.phi_max = std::max(phi.value(s0.data()), out.delta_o);
  const Eigen::MatrixXd K_ref = phi.hessian(s_ref.data());
  // Where ϕs is quadratic with a singular K (a formation's free translations), ϕs and every G_σ
  // are invariant along null(K): pin s there, and the nearest points y_σ' to s, or Newton wanders
  // along a flat valley.
  Eigen::MatrixXd N0(ns, 0);
  if (excitation_weight(model, at).quadratic) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K_ref);
    const double scale = std::max(1e-300, eig.eigenvalues().cwiseAbs().maxCoeff());
    for (Eigen::Index i = 0; i < K_ref.rows(); ++i)
      if (std::abs(eig.eigenvalues()(i)) <= 1e-9 * scale) {
        N0.conservativeResize(ns, N0.cols() + 1);
        N0.col(N0.cols() - 1) = eig.eigenvectors().col(i);
      }
  }
  const Eigen::Index z = N0.cols();
  const Eigen::VectorXd pinned = N0.transpose() * s_ref;

  const DsField Ds(model, d);
  std::vector<Eigen::MatrixXd> D;
  for (const auto& r : points) D.push_back(Ds.value(r));
  const Eigen::Index c = D[0].cols();

  std::mt19937 rng(20170101u);
  std::normal_distribution<double> normal(0.0, 1.0);
  out.D = std::numeric_limits<double>::infinity();
  for (std::size_t sigma = 0; sigma < P; ++sigma) {
    std::vector<std::size_t> others;
    for (std::size_t o = 0; o < P; ++o)
      if (o != sigma) others.push_back(o);
    const Eigen::Index n = ns + 1 + static_cast<Eigen::Index>(ns * others.size());
    auto y_at = [&](std::size_t a) { return ns + 1 + ns * a; };
    NonlinearProgram program;
    program.x_lower.assign(n, -INFINITY);
    program.x_upper.assign(n, INFINITY);
    program.x_lower[ns] = 0;  // t
    auto add_rows = [&](Eigen::Index rows, double lo, double hi) {
      for (Eigen::Index i = 0; i < rows; ++i) program.g_lower.push_back(lo), program.g_upper.push_back(hi);
    };
    add_rows(c, 0, 0);
    add_rows(1, out.delta_o, out.phi_max);
    for (std::size_t a = 0; a < others.size(); ++a) add_rows(c, 0, 0), add_rows(1, -INFINITY, 0);
    const Eigen::Index pin_row = static_cast<Eigen::Index>(program.g_lower.size());
    for (Eigen::Index i = 0; i < z; ++i) program.g_lower.push_back(pinned(i)), program.g_upper.push_back(pinned(i));
    for (std::size_t a = 0; a < others.size(); ++a) add_rows(z, 0, 0);
    const Eigen::Index m = static_cast<Eigen::Index>(program.g_lower.size());
    program.objective = [&](const double* x, double& f) { return f = x[ns], true; };
    program.gradient = [&](const double*, double* g) {
      std::fill(g, g + n, 0.0);
      g[ns] = 1;
      return true;
    };
    program.constraints = [&](const double* x, double* g) {
      const Eigen::Map<const Eigen::VectorXd> s(x, ns);
      Eigen::Map<Eigen::VectorXd>(g, c) = D[sigma].transpose() * phi.gradient(x);
      g[c] = phi.value(x);
      Eigen::Index row = c + 1;
      for (std::size_t a = 0; a < others.size(); ++a) {
        const double* y = x + y_at(a);
        Eigen::Map<Eigen::VectorXd>(g + row, c) = D[others[a]].transpose() * phi.gradient(y);
        g[row + c] = (s - Eigen::Map<const Eigen::VectorXd>(y, ns)).squaredNorm() - x[ns] * x[ns];
        row += c + 1;
      }
      if (z > 0) {
        Eigen::Map<Eigen::VectorXd>(g + pin_row, z) = N0.transpose() * s;
        for (std::size_t a = 0; a < others.size(); ++a)
          Eigen::Map<Eigen::VectorXd>(g + pin_row + z * static_cast<Eigen::Index>(a + 1), z) =
              N0.transpose() * (Eigen::Map<const Eigen::VectorXd>(x + y_at(a), ns) - s);
      }
      return std::all_of(g, g + m, [](double v) { return std::isfinite(v); });
    };
    program.constraint_jacobian = [&](const double* x, double* jac) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jac, m, n);
      J.setZero();
      const Eigen::Map<const Eigen::VectorXd> s(x, ns);
      J.block(0, 0, c, ns) = D[sigma].transpose() * phi.hessian(x);
      J.block(c, 0, 1, ns) = phi.gradient(x).transpose();
      Eigen::Index row = c + 1;
      for (std::size_t a = 0; a < others.size(); ++a) {
        const double* y = x + y_at(a);
        const Eigen::Index col = static_cast<Eigen::Index>(y_at(a));
        J.block(row, col, c, ns) = D[others[a]].transpose() * phi.hessian(y);
        const Eigen::VectorXd diff = s - Eigen::Map<const Eigen::VectorXd>(y, ns);
        J.block(row + c, 0, 1, ns) = 2 * diff.transpose();
        J.block(row + c, col, 1, ns) = -2 * diff.transpose();
        J(row + c, ns) = -2 * x[ns];
        row += c + 1;
      }
      if (z > 0) {
        J.block(pin_row, 0, z, ns) = N0.transpose();
        for (std::size_t a = 0; a < others.size(); ++a) {
          const Eigen::Index r0 = pin_row + z * static_cast<Eigen::Index>(a + 1);
          J.block(r0, 0, z, ns) = -N0.transpose();
          J.block(r0, static_cast<Eigen::Index>(y_at(a)), z, ns) = N0.transpose();
        }
      }
      return true;
    };

    if (options.exact_hessian) program.lagrangian_hessian = [&](const double* x, double, const double* lambda, double* h) {
      Eigen::Map<Eigen::MatrixXd> H(h, n, n);
      H.setZero();
      const Eigen::Map<const Eigen::VectorXd> l(lambda, m);
      H.topLeftCorner(ns, ns) = phi.contracted_third(x, D[sigma] * l.head(c)) + l(c) * phi.hessian(x);
      Eigen::Index row = c + 1;
      for (std::size_t a = 0; a < others.size(); ++a) {
        const Eigen::Index col = static_cast<Eigen::Index>(y_at(a));
        const double mu = l(row + c);  // multiplier of |s − y|² − t²
        H.block(col, col, ns, ns) = phi.contracted_third(x + col, D[others[a]] * l.segment(row, c));
        H.block(col, col, ns, ns).diagonal().array() += 2 * mu;
        H.topLeftCorner(ns, ns).diagonal().array() += 2 * mu;
        H.block(col, 0, ns, ns).diagonal().array() -= 2 * mu;
        H.block(0, col, ns, ns).diagonal().array() -= 2 * mu;
        H(ns, ns) -= 2 * mu;
        row += c + 1;
      }
      return true;
    };

    // Starts: directions in the linearised G_σ (and in range K, where ϕs changes), scaled to δo.
    const Eigen::MatrixXd N = D[sigma].transpose() * K_ref;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(N);
    const Eigen::MatrixXd tangent = lu.kernel();
    for (int k = 0; k < options.starts; ++k) {
      Eigen::VectorXd w(tangent.cols());
      for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = normal(rng);
      Eigen::VectorXd v = tangent * w;
      v -= N0 * (N0.transpose() * v);  // s starts on the pinned slice
      const double curvature = v.dot(K_ref * v);
      if (!(curvature > 1e-12 * v.squaredNorm())) continue;
      std::vector<double> x(n);
      const Eigen::VectorXd s = s_ref + std::sqrt(2 * out.delta_o / curvature) * v;
      std::copy(s.data(), s.data() + ns, x.begin());
      double t = 0;
      for (std::size_t a = 0; a < others.size(); ++a) {
        const Eigen::MatrixXd Na = D[others[a]].transpose() * K_ref;
        const Eigen::VectorXd y = s - Na.transpose() * pseudo_inverse(Na * Na.transpose()) * (Na * (s - s_ref));
        std::copy(y.data(), y.data() + ns, x.begin() + static_cast<long>(y_at(a)));
        t = std::max(t, (s - y).norm());
      }
      x[ns] = 1.01 * t + 1e-9;
      ++out.solver.starts;
      NlpResult r = solve_nlp(program, x, options.nlp);
      out.solver.iterations += r.iterations;
      if (!r.converged) {  // Newton on a degenerate problem (a formation's free translation) can stall
        NonlinearProgram quasi_newton = program;
        quasi_newton.lagrangian_hessian = nullptr;
        r = solve_nlp(quasi_newton, x, options.nlp);
        out.solver.iterations += r.iterations;
      }
      if (!r.converged) {
        if (out.solver.status.empty()) out.solver.status = r.status;
        continue;
      }
      ++out.solver.converged;
      // The value is the distance to the farthest y_σ' itself, not Ipopt's t (which may sit a
      // constraint tolerance below it).
      const Eigen::Map<const Eigen::VectorXd> s_opt(r.x.data(), ns);
      double value = 0;
      for (std::size_t a = 0; a < others.size(); ++a)
        value = std::max(value, (s_opt - Eigen::Map<const Eigen::VectorXd>(r.x.data() + y_at(a), ns)).norm());
      if (value < out.D) {
        out.D = value;
        out.sigma = static_cast<unsigned>(sigma + 1);
        out.witness = Eigen::Map<const Eigen::VectorXd>(r.x.data(), ns);
      }
    }
  }
  if (out.solver.converged == 0) {
    out.reason = out.solver.starts == 0 ? "no starting point on the switching manifolds"
                                        : fmt::format("Ipopt did not converge from any of {} starts ({})",
                                                      out.solver.starts, out.solver.status);
    out.D = 0;
    return out;
  }
  out.evaluated = true;
  out.solver.status = "converged";

  // Lemma 2's sufficient εv(D) < 2 σ(bs) D' / σ̄(Hs), with D' the strips' separation.
  out.delta_m = terms.pbsc_delta_m.value_or(-1);
  out.eps_v = terms.pbsc_eps_v.value_or(-1);
  const double dm = std::max(0.0, out.delta_m);
  out.strip_separation = out.D - 2 * dm;
  out.eps_v_delta_m = out.strip_separation > 0 ? dm : out.D / 4;
  out.bs_min = terms.bs.empty() ? 0 : *std::min_element(terms.bs.begin(), terms.bs.end());
  Sampler sampler(model);
  for (int k = 0; k < 32; ++k) {
    const Eigen::MatrixXd Hs = evaluate(d.Hs, sampler.next().values);
    out.hs_max = std::max(out.hs_max, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Hs).eigenvalues().maxCoeff());
  }
  if (out.hs_max > 0) out.eps_v_bound = 2 * out.bs_min * (out.D - 2 * out.eps_v_delta_m) / out.hs_max;
  return out;
}

}  // namespace pcdgen
