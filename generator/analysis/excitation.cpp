#include "analysis/excitation.hpp"

#include <Eigen/Eigenvalues>

#include "analysis/numeric.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

// λ_min of G restricted to range(K), with the basis of range(K) from K's eigenvectors.
ExcitationMargin margin_on_range(const Eigen::MatrixXd& K, const Eigen::MatrixXd& G) {
  ExcitationMargin m;
  m.evaluated = true;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> k(K);
  const double scale = std::max(1e-300, k.eigenvalues().cwiseAbs().maxCoeff());
  std::vector<int> range;
  for (int i = 0; i < K.rows(); ++i)
    if (std::abs(k.eigenvalues()(i)) > 1e-9 * scale) range.push_back(i);
  Eigen::MatrixXd U(K.rows(), static_cast<Eigen::Index>(range.size()));
  for (std::size_t j = 0; j < range.size(); ++j) U.col(static_cast<Eigen::Index>(j)) = k.eigenvectors().col(range[j]);
  m.dimension = static_cast<unsigned>(range.size());
  if (range.empty()) return m;
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(U.transpose() * G * U).eigenvalues();
  m.margin = std::max(0.0, ev.minCoeff());
  m.full_rank = ev.minCoeff() > 1e-9 * std::max(1e-300, ev.cwiseAbs().maxCoeff());
  return m;
}

}  // namespace

Excitation analyse_excitation(const Model& model, const Decomposition& d) {
  Excitation e;
  const ControlGoal& c = model.control;
  const unsigned ns = model.ns(), nr = model.nr();
  const auto q = model.q();
  if (c.pbsc_switching.empty() && c.pbvc_profile.empty()) {
    e.switching_set.reason = e.profile.reason = "the spec has neither a PBSC switching set nor a PBVC profile";
    return e;
  }
  // K = ∇²ϕs, which must be constant (quadratic ϕs) for Theorem 4's construction. Sparse: each
  // gradient entry is differentiated only by the coordinates it contains.
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(ns, ns);
  bool quadratic = c.present && !c.phi_s.is_zero();
  GiNaC::exmap at = model.parameter_values();
  for (unsigned i = 0; i < ns && quadratic; ++i) {
    if (!c.phi_s.has(q[i])) continue;
    const ex g = c.phi_s.diff(GiNaC::ex_to<GiNaC::symbol>(q[i])).expand();
    for (unsigned j = 0; j < ns && quadratic; ++j) {
      if (!g.has(q[j])) continue;
      const ex h = simplify(g.diff(GiNaC::ex_to<GiNaC::symbol>(q[j])));
      for (unsigned k = 0; k < model.n(); ++k) quadratic &= !h.has(q[k]);
      if (quadratic) K(i, j) = evaluate(h, at);
    }
  }
  const std::string not_quadratic = c.present ? "ϕs is not quadratic (Theorem 4's construction needs constant K)"
                                              : "the spec has no control block";
  auto gramian_at = [&](const std::vector<ex>& r) {
    GiNaC::exmap point = at;
    for (unsigned i = 0; i < nr; ++i) point[q[ns + i]] = r[i];
    const Eigen::MatrixXd Ds = evaluate(d.Ds, point);
    return Eigen::MatrixXd(K * Ds * Ds.transpose() * K);
  };
  if (!quadratic) {
    e.switching_set.reason = e.profile.reason = not_quadratic;
    return e;
  }
  if (c.pbsc_switching.empty()) {
    e.switching_set.reason = "the spec has no PBSC switching set";
  } else {
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(ns, ns);
    for (const auto& r : c.pbsc_switching) {
      std::vector<ex> values;  // switching values may name parameters (l = d): evaluate them first
      for (const auto& x : r) values.push_back(GiNaC::numeric(evaluate(x, at)));
      G += gramian_at(values);
    }
    e.switching_set = margin_on_range(K, G);
  }
  if (c.pbvc_profile.empty()) {
    e.profile.reason = "the spec has no PBVC profile";
  } else {
    e.profile_window = model.simulation.t_final;
    const int samples = 400;  // a Riemann sum over the window; ample for the profiles of Sec. V
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(ns, ns);
    for (int k = 0; k < samples; ++k) {
      GiNaC::exmap time = at;
      time[model.time] = GiNaC::numeric(k * e.profile_window / samples);
      std::vector<ex> r;
      for (unsigned i = 0; i < nr; ++i) r.push_back(GiNaC::numeric(evaluate(c.pbvc_profile[i], time)));
      G += gramian_at(r) / samples;
    }
    e.profile = margin_on_range(K, G);
  }
  return e;
}

}  // namespace pcdgen
