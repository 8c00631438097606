#include "analysis/switching_thresholds.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "analysis/definiteness.hpp"
#include "analysis/numeric.hpp"
#include "symbolic/linear_algebra.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;

// Points of the domain on a grid with its corners and edges (at most about 256 per block): the
// starting values of the certified bounds, and a cross-check that they are not below a value.
std::vector<GiNaC::exmap> grid(const GiNaC::exmap& parameters, const ShapeDomain& domain) {
  const std::size_t dims = domain.symbols.size();
  const unsigned per_axis = dims == 0 ? 1 : std::max(2u, static_cast<unsigned>(std::pow(256.0, 1.0 / dims)) + 1);
  std::size_t count = 1;
  for (std::size_t j = 0; j < dims; ++j) count *= per_axis;
  std::vector<GiNaC::exmap> points;
  for (std::size_t n = 0; n < count; ++n) {
    GiNaC::exmap p = parameters;
    std::size_t rest = n;
    for (std::size_t j = 0; j < dims; ++j) {
      const unsigned k = static_cast<unsigned>(rest % per_axis);
      rest /= per_axis;
      const Interval range = domain.finite[j] ? domain.range[j] : Interval{-2, 2};
      const double x = per_axis == 1 ? range.lo : range.lo + (range.hi - range.lo) * k / (per_axis - 1);
      p[domain.symbols[j]] = GiNaC::numeric(x);
    }
    points.push_back(p);
  }
  return points;
}

// c̄ and λ̄ over every block (their maxima over the blocks are the system's: the blocks' shape
// coordinates are independent), certified where each block's are.
void bound_c_and_lambda(const Model& model, const Decomposition& d, const ControlTerms& terms, ThresholdDerivation& t) {
  const GiNaC::exmap parameters = model.parameter_values();
  const ParameterValues values(model);         // once: a formation has hundreds of blocks
  std::vector<std::vector<double>> switching;  // the switching set's r, as numbers
  for (const matrix& r : terms.switching) {
    std::vector<double> values;
    for (unsigned i = 0; i < r.rows(); ++i) values.push_back(evaluate(r(i, 0), parameters));
    switching.push_back(values);
  }
  t.certified = true;
  std::string methods;
  for (std::size_t b = 0; b < d.blocks.size() && b < d.nu_columns.size(); ++b) {
    const Block& block = d.blocks[b];
    const std::vector<unsigned>& nu = d.nu_columns[b];
    const unsigned k = static_cast<unsigned>(nu.size());
    if (k == 0) continue;
    matrix Hs(k, k), Ds(static_cast<unsigned>(block.s.size()), k), I(k, k);
    for (unsigned i = 0; i < k; ++i) {
      I(i, i) = 1;
      for (unsigned j = 0; j < k; ++j) Hs(i, j) = d.Hs(nu[i], nu[j]);
      for (unsigned r = 0; r < block.s.size(); ++r) Ds(r, i) = d.Ds(block.s[r], nu[i]);
    }
    const matrix G = simplify_matrix(Ds.transpose().mul(Ds));
    std::vector<std::vector<double>> include;  // this block's coordinates of each switching configuration
    for (const auto& c : switching) {
      std::vector<double> values;
      for (unsigned i : block.r) values.push_back(i < c.size() ? c[i] : std::nan(""));
      include.push_back(values);
    }
    std::vector<ex> entries;
    for (unsigned i = 0; i < k; ++i)
      for (unsigned j = 0; j <= i; ++j) entries.push_back(Hs(i, j)), entries.push_back(G(i, j));
    double c_sample = 0, lambda_sample = 0;
    for (const GiNaC::exmap& at : grid(parameters, shape_domain(model, block.r, entries, include))) {
      const Eigen::MatrixXd h = evaluate(Hs, at), g = evaluate(G, at);
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> pencil(h, g);
      if (pencil.info() == Eigen::Success) lambda_sample = std::max(lambda_sample, pencil.eigenvalues().maxCoeff());
      c_sample = std::max(c_sample, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(g).eigenvalues().maxCoeff());
    }
    t.sampled_hs_gain = std::max(t.sampled_hs_gain, lambda_sample);
    t.sampled_basis_stretch = std::max(t.sampled_basis_stretch, c_sample);
    const EigenvalueBound c = largest_eigenvalue_bound(model, block.r, G, I, c_sample, include, &values);
    const EigenvalueBound lambda = largest_eigenvalue_bound(model, block.r, Hs, G, lambda_sample, include, &values);
    t.certified &= c.certified && lambda.certified;
    t.basis_stretch = std::max(t.basis_stretch, c.certified ? c.value : c_sample);
    t.hs_gain = std::max(t.hs_gain, lambda.certified ? lambda.value : lambda_sample);
    if (b == 0 || !(c.certified && lambda.certified))
      methods = fmt::format("{}c̄: {}; λ̄: {}", d.blocks.size() > 1 ? fmt::format("block {}: ", b + 1) : "", c.method,
                            lambda.method);
  }
  t.bound_method = t.certified ? "certified upper bounds over the shape bounds and the switching set (" + methods + ")"
                               : "NOT certified, the grid's maxima (" + methods + ")";
}

}  // namespace

ThresholdDerivation switching_thresholds(const Model& model, const Decomposition& d, const ControlTerms& terms,
                                         double D, const std::string& D_source) {
  ThresholdDerivation t;
  SwitchingThresholds& v = t.value;
  v = terms.pbsc_thresholds.value;  // the practice settings as given
  v.manifold_separation = D;
  t.D_source = D_source;
  if (!(D > 0)) {
    t.reason = "the switching manifolds are not separated (D = 0): condition (28) cannot hold";
    return t;
  }
  // δm: the spec's when the strips are then apart, else D/4 (strips D/2 apart).
  const double spec_dm = terms.pbsc_thresholds.has("delta_m") ? terms.pbsc_thresholds.value.delta_m : -1;
  if (spec_dm > 0 && D - 2 * spec_dm > 0) {
    v.delta_m = spec_dm, t.delta_m_source = "spec";
  } else {
    v.delta_m = D / 4;
    t.delta_m_source = spec_dm > 0 ? fmt::format(
                                         "D/4 (the spec's δm = {:.4g} leaves no gap between strips: "
                                         "D − 2δm = {:.4g} ≤ 0)",
                                         spec_dm, D - 2 * spec_dm)
                                   : "D/4 (not given in the spec)";
  }
  v.separation = D - 2 * v.delta_m;
  // PBSC's own bs: Lemma 2's bound is of the controller that switches.
  const std::vector<double>& bs = terms.pbsc_gains.bs;
  t.bs_min = bs.empty() ? 0 : *std::min_element(bs.begin(), bs.end());
  bound_c_and_lambda(model, d, terms, t);
  if (!(t.hs_gain > 0) || !(t.basis_stretch > 0) || !(t.bs_min > 0)) {
    t.reason = "Hs, DsᵀDs or bs is not positive on the shape bounds";
    return t;
  }
  v.eps_v_bound = 2 * t.bs_min * v.separation / (t.basis_stretch * t.hs_gain);
  if (terms.pbsc_thresholds.has("eps_v")) {
    v.eps_v = terms.pbsc_thresholds.value.eps_v, t.eps_v_source = "spec";
    t.eps_v_above_bound = v.eps_v >= v.eps_v_bound;
  } else {
    v.eps_v = 0.9 * v.eps_v_bound;  // the threshold is strict: εv < εv*
    t.eps_v_source = fmt::format("0.9 × the heuristic threshold εv* of Lemma 2's argument (c̄ = {:.6g}, λ̄ = {:.6g}, {})",
                                 t.basis_stretch, t.hs_gain,
                                 t.certified ? "certified over the bounds and the switching set"
                                             : "sampled on a grid of the bounds, NOT certified");
  }
  t.available = true;
  return t;
}

}  // namespace pcdgen
