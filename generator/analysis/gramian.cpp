#include "analysis/gramian.hpp"

#include <Eigen/Eigenvalues>

#include "analysis/numeric.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {

using GiNaC::ex;

ExcitationWeight excitation_weight(const Model& model, const GiNaC::exmap& at) {
  const ControlGoal& c = model.control;
  const unsigned ns = model.ns();
  const auto q = model.q();
  ExcitationWeight w;
  w.K = Eigen::MatrixXd::Zero(ns, ns);
  // A barrier factor's poles make ϕs no polynomial (docs/obstacles.md): not quadratic, decided
  // without simplifying its second derivatives over the common denominator Π β_b³.
  w.quadratic = c.present && !c.phi_s.is_zero() && !(c.obstacles && !c.obstacles->barriers.empty());
  for (unsigned i = 0; i < ns && w.quadratic; ++i) {
    if (!c.phi_s.has(q[i])) continue;
    const ex g = c.phi_s.diff(GiNaC::ex_to<GiNaC::symbol>(q[i])).expand();
    for (unsigned j = 0; j < ns && w.quadratic; ++j) {
      if (!g.has(q[j])) continue;
      const ex h = simplify(g.diff(GiNaC::ex_to<GiNaC::symbol>(q[j])));
      for (unsigned k = 0; k < model.n(); ++k) w.quadratic &= !h.has(q[k]);
      if (w.quadratic) w.K(i, j) = evaluate(h, at);
    }
  }
  if (!w.quadratic) {
    w.K = Eigen::MatrixXd::Identity(ns, ns);
    w.U = w.K;
    return w;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> k(w.K);
  const double scale = std::max(1e-300, k.eigenvalues().cwiseAbs().maxCoeff());
  std::vector<int> range;
  for (int i = 0; i < w.K.rows(); ++i)
    if (std::abs(k.eigenvalues()(i)) > 1e-9 * scale) range.push_back(i);
  w.U.resize(ns, static_cast<Eigen::Index>(range.size()));
  for (std::size_t j = 0; j < range.size(); ++j) w.U.col(static_cast<Eigen::Index>(j)) = k.eigenvectors().col(range[j]);
  return w;
}

namespace {
GiNaC::exmap with_overrides(const Model& model, const std::vector<std::pair<std::string, double>>& overrides) {
  GiNaC::exmap at = model.parameter_values();
  for (const auto& [name, value] : overrides)
    for (const auto& g : model.control.gains)
      if (g.name.name == name) at[g.name.symbol] = value;
  return at;
}
}  // namespace

GiNaC::exmap pbvc_values(const Model& model) { return with_overrides(model, model.control.pbvc.gains); }
GiNaC::exmap pbsc_values(const Model& model) { return with_overrides(model, model.control.pbsc.gains); }

DsField::DsField(const Model& model, const Decomposition& d) {
  const GiNaC::exmap at = model.parameter_values();
  for (const auto& r : model.r) r_.push_back(r.symbol);
  // Only the nonzero entries of Ds are kept, and each is differentiated only by the shape
  // coordinates it contains: ∂Ds/∂rⱼ of a formation has the nonzeros of robot j alone.
  std::vector<CompiledMatrix::Entry> nonzeros;
  std::vector<std::vector<CompiledMatrix::Entry>> derivatives(r_.size());
  for (unsigned i = 0; i < d.Ds.rows(); ++i)
    for (unsigned j = 0; j < d.Ds.cols(); ++j) {
      if (d.Ds(i, j).is_zero()) continue;
      const ex e = d.Ds(i, j).subs(at);
      nonzeros.push_back({i, j, e});
      for (std::size_t k = 0; k < r_.size(); ++k)
        if (e.has(r_[k])) derivatives[k].push_back({i, j, e.diff(r_[k])});
    }
  Ds_ = CompiledMatrix(d.Ds.rows(), d.Ds.cols(), nonzeros, r_);
  for (const auto& entries : derivatives) dDs_.emplace_back(d.Ds.rows(), d.Ds.cols(), entries, r_);
}

Eigen::MatrixXd DsField::value(const Eigen::VectorXd& r) const {
  Eigen::MatrixXd out(Ds_.rows(), Ds_.cols());
  Ds_.evaluate(r.data(), out.data());
  return out;
}

Eigen::SparseMatrix<double> DsField::sparse_value(const Eigen::VectorXd& r) const {
  std::vector<Eigen::Triplet<double>> entries;
  Ds_.evaluate_nonzeros(r.data(), entries);
  Eigen::SparseMatrix<double> out(Ds_.rows(), Ds_.cols());
  out.setFromTriplets(entries.begin(), entries.end());
  return out;
}

Eigen::MatrixXd DsField::derivative(const Eigen::VectorXd& r, unsigned j) const {
  Eigen::MatrixXd out(Ds_.rows(), Ds_.cols());
  dDs_[j].evaluate(r.data(), out.data());
  return out;
}

Eigen::SparseMatrix<double> DsField::sparse_derivative(const Eigen::VectorXd& r, unsigned j) const {
  std::vector<Eigen::Triplet<double>> entries;
  dDs_[j].evaluate_nonzeros(r.data(), entries);
  Eigen::SparseMatrix<double> out(Ds_.rows(), Ds_.cols());
  out.setFromTriplets(entries.begin(), entries.end());
  return out;
}

std::vector<Eigen::VectorXd> spec_switching_points(const Model& model) {
  const GiNaC::exmap at = model.parameter_values();
  std::vector<Eigen::VectorXd> out;
  for (const auto& point : model.control.pbsc_switching) {
    Eigen::VectorXd r(model.nr());
    for (unsigned i = 0; i < model.nr(); ++i) r(i) = evaluate(point[i], at);
    out.push_back(r);
  }
  return out;
}

Eigen::MatrixXd excitation_gramian(const ExcitationWeight& weight, const DsField& Ds,
                                   const std::vector<Eigen::VectorXd>& points) {
  // Σₖ K Ds Dsᵀ K = K (Σₖ Ds Dsᵀ) K: the inner sum is as sparse as Ds Dsᵀ (block diagonal for
  // independent robots), so the dense work is two products with K, once, not one per point.
  Eigen::SparseMatrix<double> P(weight.K.rows(), weight.K.cols());
  for (const auto& r : points) {
    const Eigen::SparseMatrix<double> D = Ds.sparse_value(r);
    P += D * D.transpose();
  }
  const Eigen::MatrixXd PK = P * weight.K;
  return weight.K * PK;
}

GramianMargin margin_on_range(const Eigen::MatrixXd& U, const Eigen::MatrixXd& G) {
  GramianMargin m;
  if (U.cols() == 0) return m;
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(U.transpose() * G * U).eigenvalues();
  m.margin = std::max(0.0, ev.minCoeff());
  m.full_rank = ev.minCoeff() > 1e-9 * std::max(1e-300, ev.cwiseAbs().maxCoeff());
  return m;
}

}  // namespace pcdgen
