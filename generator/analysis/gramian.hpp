#pragma once
// The excitation Gramian of Theorem 4 as a numeric function of the shape r, with its exact
// derivatives: Ds(r) and ∂Ds/∂rⱼ are GiNaC expressions (parameters at their defaults) evaluated at
// the r the caller asks for. With a quadratic ϕs of Hessian K the Gramian is Σ K Ds Dsᵀ K, judged
// on range(K) (a formation's K = ks L⊗I is singular along rigid translations); otherwise K = I.
#include <ginac/ginac.h>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <vector>

#include "analysis/compiled_expression.hpp"
#include "analysis/decomposition.hpp"
#include "model/model.hpp"

namespace pcdgen {

struct ExcitationWeight {
  bool quadratic = false;  // ϕs has a constant Hessian
  Eigen::MatrixXd K;       // ∇²ϕs at the default parameters (I when not quadratic)
  Eigen::MatrixXd U;       // orthonormal basis of range(K), ns x dim
};

// K = ∇²ϕs if it is constant, at the given parameter and gain values; sparse (each gradient
// entry is differentiated only by the coordinates it contains).
ExcitationWeight excitation_weight(const Model& model, const GiNaC::exmap& at);

class DsField {
 public:
  DsField(const Model& model, const Decomposition& d);
  unsigned nr() const { return static_cast<unsigned>(r_.size()); }
  Eigen::MatrixXd value(const Eigen::VectorXd& r) const;                                      // Ds(r)
  Eigen::SparseMatrix<double> sparse_value(const Eigen::VectorXd& r) const;                   // Ds(r), its nonzeros
  Eigen::MatrixXd derivative(const Eigen::VectorXd& r, unsigned j) const;                     // ∂Ds/∂rⱼ (r)
  Eigen::SparseMatrix<double> sparse_derivative(const Eigen::VectorXd& r, unsigned j) const;  // its nonzeros

 private:
  std::vector<GiNaC::symbol> r_;
  CompiledMatrix Ds_;
  std::vector<CompiledMatrix> dDs_;  // one per shape coordinate
};

// The spec's PBSC switching set {r_σ}, evaluated (switching values may name parameters, l = d).
std::vector<Eigen::VectorXd> spec_switching_points(const Model& model);

// G = Σₖ K Ds(rₖ) Ds(rₖ)ᵀ K (ns x ns) over the given shapes: Theorem 4's Gramian of a switching
// set, or (divided by their number) of a profile's samples.
Eigen::MatrixXd excitation_gramian(const ExcitationWeight& weight, const DsField& Ds,
                                   const std::vector<Eigen::VectorXd>& points);

// λ_min of UᵀGU, with the rank verdict (> 1e-9 relative to λ_max).
struct GramianMargin {
  double margin = 0;
  bool full_rank = false;
};
GramianMargin margin_on_range(const Eigen::MatrixXd& U, const Eigen::MatrixXd& G);

// The profile average over [0, window): a left Riemann sum over this many instants, shared by
// the report and the design so both quote the same number.
inline constexpr int kProfileSamples = 400;

// Parameter and gain values as PBVC (or PBSC) runs with them (control.pbvc.gains or
// control.pbsc.gains overrides applied).
GiNaC::exmap pbvc_values(const Model& model);
GiNaC::exmap pbsc_values(const Model& model);

}  // namespace pcdgen
