#include "analysis/switching_thresholds.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "analysis/control_terms.hpp"
#include "analysis/numeric.hpp"

namespace pcdgen {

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
  t.bs_min = terms.bs.empty() ? 0 : *std::min_element(terms.bs.begin(), terms.bs.end());
  Sampler sampler(model, 20170316u);
  for (int k = 0; k < 64; ++k) {
    const SamplePoint at = sampler.next();
    const Eigen::MatrixXd Hs = evaluate(d.Hs, at.values), Ds = evaluate(d.Ds, at.values);
    const Eigen::MatrixXd G = Ds.transpose() * Ds;
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> pencil(Hs, G);
    t.hs_gain = std::max(t.hs_gain, pencil.eigenvalues().maxCoeff());
    t.basis_stretch =
        std::max(t.basis_stretch, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G).eigenvalues().maxCoeff());
  }
  if (!(t.hs_gain > 0) || !(t.basis_stretch > 0) || !(t.bs_min > 0)) {
    t.reason = "Hs, DsᵀDs or bs is not positive at the sample points";
    return t;
  }
  v.eps_v_bound = 2 * t.bs_min * v.separation / (t.basis_stretch * t.hs_gain);
  if (terms.pbsc_thresholds.has("eps_v")) {
    v.eps_v = terms.pbsc_thresholds.value.eps_v, t.eps_v_source = "spec";
    t.eps_v_above_bound = v.eps_v >= v.eps_v_bound;
  } else {
    v.eps_v = 0.9 * v.eps_v_bound;  // Lemma 2 needs a strict inequality
    t.eps_v_source = "0.9 × Lemma 2's bound";
  }
  t.available = true;
  return t;
}

SwitchingThresholds generated_thresholds(const ControlTerms& terms) {
  if (terms.thresholds && terms.thresholds->available) return terms.thresholds->value;
  SwitchingThresholds v = terms.pbsc_thresholds.value;
  v.separation = v.manifold_separation = v.eps_v_bound = 0;
  return v;
}

}  // namespace pcdgen
