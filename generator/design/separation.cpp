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
#include "analysis/switching_thresholds.hpp"
#include "design/design.hpp"
#include "design/sparse_assembly.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using ConstMap = Eigen::Map<const Vector>;

// ϕs, ∇ϕs, ∇²ϕs and the third derivatives ∂ⱼ∇²ϕs as compiled functions of s, each kept by its
// nonzeros. ∂ⱼ is taken only of the Hessian entries that contain sⱼ: a formation's ϕs couples
// neighbours only, so the tensor has the few nonzeros of those couplings, not ns³.
class Potential {
 public:
  using Structure = std::vector<std::pair<unsigned, unsigned>>;
  Potential(const Model& model, const ControlTerms& terms, const GiNaC::exmap& at) : ns_(model.ns()) {
    std::vector<GiNaC::symbol> s;
    for (const auto& c : model.s) s.push_back(c.symbol);
    const GiNaC::matrix hess = GiNaC::ex_to<GiNaC::matrix>(terms.hess_phi.subs(at).evalm());
    phi_ = CompiledExpression(model.control.phi_s.subs(at), s);
    grad_ = CompiledMatrix(GiNaC::ex_to<GiNaC::matrix>(terms.grad_phi.subs(at).evalm()), s);
    hess_ = CompiledMatrix(hess, s);
    hess_at_ = hess_.structure();
    // A barrier factor's poles make ϕs no polynomial, so not quadratic; the zero test of its third
    // derivatives would bring them over the common denominator Π β_b⁴ to say so.
    quadratic_ = !terms.hess_phi_pattern;
    std::vector<std::vector<CompiledMatrix::Entry>> third(ns_);
    for (const auto& [a, b] : hess_at_)
      for (unsigned j = 0; j < ns_; ++j) {
        if (!hess(a, b).has(s[j])) continue;  // ∂ⱼ of an entry without sⱼ is exactly zero
        const GiNaC::ex t = hess(a, b).diff(s[j]);
        if (quadratic_) quadratic_ = is_zero_exactly(t);
        third[j].push_back({a, b, t});
      }
    for (const auto& entries : third) {
      third_.emplace_back(ns_, ns_, entries, s);
      third_at_.push_back(third_.back().structure());
    }
  }
  // ϕs is quadratic: its Hessian K is constant (all third derivatives vanish).
  bool quadratic() const { return quadratic_; }
  double value(const double* s) const { return phi_(s); }
  Vector gradient(const double* s) const {
    Vector g(ns_);
    grad_.evaluate(s, g.data());
    return g;
  }
  Matrix hessian(const double* s) const {
    Matrix H(ns_, ns_);
    hess_.evaluate(s, H.data());
    return H;
  }
  const CompiledMatrix& gradient_field() const { return grad_; }  // ∇ϕs, ns x 1
  const CompiledMatrix& hessian_field() const { return hess_; }
  const Structure& hessian_structure() const { return hess_at_; }
  const CompiledMatrix& third_field(unsigned j) const { return third_[j]; }  // ∂ⱼ∇²ϕs
  const Structure& third_structure(unsigned j) const { return third_at_[j]; }

 private:
  unsigned ns_;
  bool quadratic_ = true;
  CompiledExpression phi_;
  CompiledMatrix grad_, hess_;
  Structure hess_at_;
  std::vector<CompiledMatrix> third_;
  std::vector<Structure> third_at_;
};

Matrix pseudo_inverse(const Matrix& A) { return A.completeOrthogonalDecomposition().pseudoInverse(); }

// A minimiser of ϕs to linearise the manifolds at: s_d, or for a formation (s_d not given) the
// formation nearest s0, by Newton steps.
Vector reference_point(const Model& model, const Potential& phi, const GiNaC::exmap& at, const Vector& s0) {
  bool target = true;
  for (unsigned i = 0; i < model.ns(); ++i) target &= model.control.target_given[i];
  Vector s = s0;
  if (target)
    for (unsigned i = 0; i < model.ns(); ++i) s(i) = evaluate(model.control.target[i], at);
  for (int k = 0; k < 50; ++k) {
    const Vector g = phi.gradient(s.data());
    if (g.norm() < 1e-13) break;
    s -= pseudo_inverse(phi.hessian(s.data())) * g;
  }
  return s;
}

// Where ϕs is quadratic with a singular K (a formation's free translations), ϕs and every G_σ
// are invariant along null(K): the returned basis lets the problem pin s there, and the nearest
// points y_σ' to s, or Newton wanders along a flat valley.
Matrix invariant_directions(const Potential& phi, const Matrix& K) {
  Matrix N0(K.rows(), 0);
  if (!phi.quadratic()) return N0;
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(K);
  const double scale = std::max(1e-300, eig.eigenvalues().cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < K.rows(); ++i)
    if (std::abs(eig.eigenvalues()(i)) <= 1e-9 * scale) {
      N0.conservativeResize(Eigen::NoChange, N0.cols() + 1);
      N0.col(N0.cols() - 1) = eig.eigenvectors().col(i);
    }
  return N0;
}

// The epigraph NLP for one σ. Variables x = [s; t; y_σ'...]; rows: G_σ (c), the level band (1),
// per σ': G_σ' (c) and the distance (1); then the pins (z, and z per σ'). Jacobian and Hessian go
// to Ipopt by their symbolic nonzeros (design/sparse_assembly.hpp): a manifold row touches the
// robots that one column of Ds and the couplings of ∇²ϕs reach, so for a formation the KKT
// matrix is sparse but for the few dense rows (level, distances, pins).
class SeparationProblem {
 public:
  SeparationProblem(const Potential& phi, const std::vector<Matrix>& D, std::size_t sigma, double delta_o,
                    double phi_max, const Matrix& N0, const Vector& pinned, bool exact_hessian)
      : phi_(phi), D_(D), sigma_(sigma), N0_(N0), ns_(N0.rows()), c_(D[0].cols()), z_(N0.cols()) {
    for (std::size_t o = 0; o < D.size(); ++o) {
      if (o != sigma) others_.push_back(o);
      D_rows_.push_back(D[o].sparseView());  // Ds(r_o) is fixed: its exact zeros never contribute
    }
    n_ = ns_ + 1 + ns_ * static_cast<Eigen::Index>(others_.size());
    p_.x_lower.assign(n_, -INFINITY);
    p_.x_upper.assign(n_, INFINITY);
    p_.x_lower[ns_] = 0;  // t
    rows(c_, 0, 0);
    rows(1, delta_o, phi_max);
    for (std::size_t a = 0; a < others_.size(); ++a) rows(c_, 0, 0), rows(1, -INFINITY, 0);
    pin_row_ = static_cast<Eigen::Index>(p_.g_lower.size());
    for (Eigen::Index i = 0; i < z_; ++i) p_.g_lower.push_back(pinned(i)), p_.g_upper.push_back(pinned(i));
    for (std::size_t a = 0; a < others_.size(); ++a) rows(z_, 0, 0);
    m_ = static_cast<Eigen::Index>(p_.g_lower.size());
    p_.objective = [this](const double* x, double& f) { return f = x[ns_], true; };
    p_.gradient = [this](const double*, double* g) {
      std::fill(g, g + n_, 0.0);
      g[ns_] = 1;
      return true;
    };
    p_.constraints = [this](const double* x, double* g) { return constraints(x, g); };
    p_.constraint_jacobian = [this](const double* x, double* J) { return jacobian(x, J); };
    // One recording pass of each fixes the structures (values at x = 0, λ = 0 are not used).
    const std::vector<double> x0(n_, 0.0), l0(m_, 0.0);
    jacobian(x0.data(), nullptr);
    p_.jacobian_pattern = jacobian_.pattern();
    if (exact_hessian) {
      hessian(x0.data(), l0.data(), nullptr);
      p_.hessian_pattern = hessian_.pattern();
      p_.lagrangian_hessian = [this](const double* x, double, const double* l, double* H) { return hessian(x, l, H); };
    }
  }
  SeparationProblem(const SeparationProblem&) = delete;  // the callbacks hold `this`
  SeparationProblem& operator=(const SeparationProblem&) = delete;

  const NonlinearProgram& program() const { return p_; }

  // A start: s on the linearised G_σ at the level δo, each y_σ' the projection of s onto the
  // linearised G_σ', t just above the largest distance.
  std::vector<double> start(const Vector& s, const Vector& s_ref, const Matrix& K) const {
    std::vector<double> x(n_);
    std::copy(s.data(), s.data() + ns_, x.begin());
    double t = 0;
    for (std::size_t a = 0; a < others_.size(); ++a) {
      const Matrix Na = D_[others_[a]].transpose() * K;
      const Vector y = s - Na.transpose() * pseudo_inverse(Na * Na.transpose()) * (Na * (s - s_ref));
      std::copy(y.data(), y.data() + ns_, x.begin() + y_at(a));
      t = std::max(t, (s - y).norm());
    }
    x[ns_] = 1.01 * t + 1e-9;
    return x;
  }

  // The distance to the farthest y_σ' itself, not the epigraph t (which may sit a constraint
  // tolerance below it).
  double value(const std::vector<double>& x) const {
    double v = 0;
    for (std::size_t a = 0; a < others_.size(); ++a)
      v = std::max(v, (ConstMap(x.data(), ns_) - ConstMap(x.data() + y_at(a), ns_)).norm());
    return v;
  }

 private:
  using SparseRows = Eigen::SparseMatrix<double, Eigen::RowMajor>;

  Eigen::Index y_at(std::size_t a) const { return ns_ + 1 + ns_ * static_cast<Eigen::Index>(a); }
  Eigen::Index pin_y_at(std::size_t a) const { return pin_row_ + z_ * static_cast<Eigen::Index>(a + 1); }
  void rows(Eigen::Index count, double lo, double hi) {
    for (Eigen::Index i = 0; i < count; ++i) p_.g_lower.push_back(lo), p_.g_upper.push_back(hi);
  }

  bool constraints(const double* x, double* g) const {
    const ConstMap s(x, ns_);
    Eigen::Map<Vector>(g, c_) = D_rows_[sigma_].transpose() * phi_.gradient(x);
    g[c_] = phi_.value(x);
    Eigen::Index row = c_ + 1;
    for (std::size_t a = 0; a < others_.size(); ++a, row += c_ + 1) {
      const double* y = x + y_at(a);
      Eigen::Map<Vector>(g + row, c_) = D_rows_[others_[a]].transpose() * phi_.gradient(y);
      g[row + c_] = (s - ConstMap(y, ns_)).squaredNorm() - x[ns_] * x[ns_];
    }
    if (z_ > 0) {
      Eigen::Map<Vector>(g + pin_row_, z_) = N0_.transpose() * s;
      for (std::size_t a = 0; a < others_.size(); ++a)
        Eigen::Map<Vector>(g + pin_y_at(a), z_) = N0_.transpose() * (ConstMap(x + y_at(a), ns_) - s);
    }
    return std::all_of(g, g + m_, [](double v) { return std::isfinite(v); });
  }

  // The rows Ds(r_o)ᵀ∇²ϕs(v) of o's manifold constraint at v (s, or a y_σ'), from (row, col):
  // entry (i, k) is Σⱼ D(j, i) ∇²ϕs(v)(j, k), one term per nonzero of ∇²ϕs and of D's row j.
  void manifold_rows(Eigen::Index row, Eigen::Index col, const SparseRows& D, const double* v,
                     SparseAssembly& J) const {
    phi_.hessian_field().evaluate_nonzeros(v, entries_);
    for (const auto& h : entries_)
      for (SparseRows::InnerIterator d(D, h.row()); d; ++d) J.add(row + d.col(), col + h.col(), d.value() * h.value());
  }

  // `values` nullptr: the recording pass.
  bool jacobian(const double* x, double* values) const {
    jacobian_.begin(values);
    manifold_rows(0, 0, D_rows_[sigma_], x, jacobian_);
    phi_.gradient_field().evaluate_nonzeros(x, entries_);
    for (const auto& e : entries_) jacobian_.add(c_, e.row(), e.value());
    Eigen::Index row = c_ + 1;
    for (std::size_t a = 0; a < others_.size(); ++a, row += c_ + 1) {
      const Eigen::Index y = y_at(a);
      manifold_rows(row, y, D_rows_[others_[a]], x + y, jacobian_);
      for (Eigen::Index i = 0; i < ns_; ++i) {  // ∂/∂(s, y) of |s − y|²
        jacobian_.add(row + c_, i, 2 * (x[i] - x[y + i]));
        jacobian_.add(row + c_, y + i, -2 * (x[i] - x[y + i]));
      }
      jacobian_.add(row + c_, ns_, -2 * x[ns_]);
    }
    for (Eigen::Index i = 0; i < z_; ++i)
      for (Eigen::Index j = 0; j < ns_; ++j) {
        jacobian_.add(pin_row_ + i, j, N0_(j, i));
        for (std::size_t a = 0; a < others_.size(); ++a) {
          jacobian_.add(pin_y_at(a) + i, j, -N0_(j, i));
          jacobian_.add(pin_y_at(a) + i, y_at(a) + j, N0_(j, i));
        }
      }
    jacobian_.end();
    return true;
  }

  // factor × the lower triangle of a symmetric compiled matrix at v, placed at (at, at). Not
  // evaluated when factor is 0 (it may be undefined where it does not count), but its entries
  // are still added, as zeros, so every pass makes the same calls.
  void add_lower(const CompiledMatrix& m, const Potential::Structure& structure, const double* v, double factor,
                 Eigen::Index at, SparseAssembly& H) const {
    if (factor == 0) {
      for (const auto& [i, j] : structure)
        if (i >= j) H.add(at + i, at + j, 0.0);
      return;
    }
    m.evaluate_nonzeros(v, entries_);
    for (const auto& e : entries_)
      if (e.row() >= e.col()) H.add(at + e.row(), at + e.col(), factor * e.value());
  }
  // Σⱼ wⱼ ∂ⱼ∇²ϕs(v) at (at, at): the curvature of the manifold constraint wᵀ∇ϕs.
  void contracted_third(const double* v, const Vector& w, Eigen::Index at, SparseAssembly& H) const {
    for (Eigen::Index j = 0; j < ns_; ++j) {
      const auto u = static_cast<unsigned>(j);
      add_lower(phi_.third_field(u), phi_.third_structure(u), v, w(j), at, H);
    }
  }

  // Σ λᵢ ∇²gᵢ, lower triangle (the objective t is linear); the pins are linear too.
  bool hessian(const double* x, const double* lambda, double* values) const {
    hessian_.begin(values);
    const ConstMap l(lambda, m_);
    contracted_third(x, D_rows_[sigma_] * l.head(c_), 0, hessian_);
    add_lower(phi_.hessian_field(), phi_.hessian_structure(), x, l(c_), 0, hessian_);
    Eigen::Index row = c_ + 1;
    for (std::size_t a = 0; a < others_.size(); ++a, row += c_ + 1) {
      const Eigen::Index col = y_at(a);
      const double mu = l(row + c_);  // multiplier of |s − y|² − t²
      contracted_third(x + col, D_rows_[others_[a]] * l.segment(row, c_), col, hessian_);
      for (Eigen::Index i = 0; i < ns_; ++i) {
        hessian_.add(col + i, col + i, 2 * mu);
        hessian_.add(i, i, 2 * mu);
        hessian_.add(col + i, i, -2 * mu);
      }
      hessian_.add(ns_, ns_, -2 * mu);
    }
    hessian_.end();
    return true;
  }

  const Potential& phi_;
  const std::vector<Matrix>& D_;    // dense, for the starting points
  std::vector<SparseRows> D_rows_;  // the same, by rows, for the derivatives
  std::size_t sigma_;
  std::vector<std::size_t> others_;
  const Matrix& N0_;
  Eigen::Index ns_, c_, z_, n_ = 0, m_ = 0, pin_row_ = 0;
  NonlinearProgram p_;
  mutable SparseAssembly jacobian_, hessian_;
  mutable std::vector<Eigen::Triplet<double>> entries_;  // scratch for evaluate_nonzeros
};

// The heuristic threshold εv*(D) of Lemma 2's argument, as the generated PBSC uses it
// (analysis/switching_thresholds.hpp, which says why it is not a proved bound): εv < 2 σ(bs)
// (D − 2δm) / (c̄ λ̄), with the spec's δm if the strips are then apart, else D/4; c̄ and λ̄ are
// certified over the bounds. hs_max is c̄ λ̄, which is σ̄(Hs) for an orthonormal Ds.
void lemma2_bound(const Model& model, const Decomposition& d, const ControlTerms& terms, SeparationDistance& out) {
  const Given<SwitchingThresholds>& spec = terms.pbsc_thresholds;
  out.delta_m = spec.has("delta_m") ? spec.value.delta_m : -1;
  out.eps_v = spec.has("eps_v") ? spec.value.eps_v : -1;
  out.strip_separation = out.D - 2 * std::max(0.0, out.delta_m);
  const ThresholdDerivation t = switching_thresholds(model, d, terms, out.D, "separation");
  out.eps_v_delta_m = t.available ? t.value.delta_m : out.D / 4;
  out.bs_min = t.bs_min;
  out.hs_max = t.hs_gain * t.basis_stretch;
  out.eps_v_bound = t.available ? t.value.eps_v_bound : 0;
}

}  // namespace

SeparationDistance separation_distance(const Model& model, const Decomposition& d, const ControlTerms& terms,
                                       const std::vector<Eigen::VectorXd>& points, const DesignOptions& options) {
  SeparationDistance out;
  const unsigned ns = model.ns();
  if (!model.control.present || model.control.phi_s.is_zero()) {
    out.reason = "the spec has no navigation potential ϕs";
    return out;
  }
  if (points.size() < 2) {
    out.reason = "a switching set needs at least two configurations to be separated";
    return out;
  }
  out.delta_o = options.delta_o >= 0 ? options.delta_o : (terms.pbsc_stop.has("phi") ? terms.pbsc_stop.value.phi : -1);
  if (out.delta_o <= 0) {
    out.reason = "no level δo: give control.pbsc.stop.phi in the spec or --delta-o";
    return out;
  }
  const GiNaC::exmap at = pbsc_values(model);
  const Potential phi(model, terms, at);
  Vector s0(ns);
  for (unsigned i = 0; i < ns; ++i) s0(i) = evaluate(model.simulation.q0[i], at);
  const Vector s_ref = reference_point(model, phi, at, s0);
  out.phi_max = std::max(phi.value(s0.data()), out.delta_o);
  const Matrix K = phi.hessian(s_ref.data());
  const Matrix N0 = invariant_directions(phi, K);
  const Vector pinned = N0.transpose() * s_ref;
  const DsField Ds(model, d);
  std::vector<Matrix> D;
  for (const auto& r : points) D.push_back(Ds.value(r));

  std::mt19937 rng(20170101u);
  std::normal_distribution<double> normal(0.0, 1.0);
  out.D = std::numeric_limits<double>::infinity();
  for (std::size_t sigma = 0; sigma < points.size(); ++sigma) {
    const SeparationProblem problem(phi, D, sigma, out.delta_o, out.phi_max, N0, pinned, options.exact_hessian);
    // Starting directions in the linearised G_σ and in range K (where ϕs changes).
    const Matrix tangent = Eigen::FullPivLU<Matrix>(D[sigma].transpose() * K).kernel();
    for (int k = 0; k < options.starts; ++k) {
      Vector w(tangent.cols());
      for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = normal(rng);
      Vector v = tangent * w;
      v -= N0 * (N0.transpose() * v);  // s starts on the pinned slice
      const double curvature = v.dot(K * v);
      if (!(curvature > 1e-12 * v.squaredNorm())) continue;
      const std::vector<double> x0 = problem.start(s_ref + std::sqrt(2 * out.delta_o / curvature) * v, s_ref, K);
      ++out.solver.starts;
      NlpResult r = solve_nlp(problem.program(), x0, options.nlp);
      out.solver.iterations += r.iterations;
      if (!r.converged && problem.program().lagrangian_hessian) {  // Newton can stall where quasi-Newton does not
        NonlinearProgram quasi_newton = problem.program();
        quasi_newton.lagrangian_hessian = nullptr;
        r = solve_nlp(quasi_newton, x0, options.nlp);
        out.solver.iterations += r.iterations;
      }
      if (!r.converged) {
        if (out.solver.status.empty()) out.solver.status = r.status;
        continue;
      }
      ++out.solver.converged;
      const double value = problem.value(r.x);
      if (value < out.D) {
        out.D = value;
        out.sigma = static_cast<unsigned>(sigma + 1);
        out.witness = ConstMap(r.x.data(), ns);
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
  lemma2_bound(model, d, terms, out);
  return out;
}

}  // namespace pcdgen
