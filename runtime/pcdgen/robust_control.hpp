// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// Sec. IV-D made concrete: the adaptive PBVC and the robust (sliding-mode) PBSC, for the inertial
// parameters θ the spec marks uncertain. The generator proved that S, SᵀB and Sᵀ(τ0 − ∂V/∂q) do not
// depend on θ and that Qsr is affine in it (Model::uncertainty_available), so with ur a PD-type law
// the only uncertain term of eq. (19) is Q̂sr ṙ, and
//   Qsr(θ) ṙ = Qsr(θ0) ṙ + Y (θ − θ0),   Y = Dsᵀ Yc2 = [∂Qsr/∂θ1 ṙ, …, ∂Qsr/∂θl ṙ]   (eq. 33),
// θ0 the controller's parameters P. Allocation-free.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <algorithm>
#include <cmath>

#include "pcdgen/dynamics.hpp"

namespace pcdgen {

template <class Model>
using ThetaVec = Vec<Model::uncertain_count>;

// The uncertain parameters' values in P (θ0 of the comment above).
template <class Model>
ThetaVec<Model> uncertain_values(typename Model::Params P) noexcept {
  ThetaVec<Model> theta;
  for (int k = 0; k < Model::uncertain_count; ++k) theta(k) = Model::parameter(P, Model::uncertain_parameters[k]);
  return theta;
}

// ∂Qsr/∂θk at (q, v) and the regressor Y of eq. (33), column k = ∂Qsr/∂θk ṙ.
template <class Model>
struct Regressor {
  std::array<Mat<Model::nu, Model::nr>, Model::uncertain_count> dQ;
  Mat<Model::nu, Model::uncertain_count> Y;
};

template <class Model>
void evaluate_regressor(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                        Regressor<Model>& reg) noexcept {
  if constexpr (Model::uncertainty_available) {
    Model::qsr_parameter_derivatives(P, q, v, reg.dQ);
    const auto rdot = v.template tail<Model::nr>();
    for (int k = 0; k < Model::uncertain_count; ++k) reg.Y.col(k).noalias() = reg.dQ[k] * rdot;
  } else {
    for (auto& d : reg.dQ) d.setZero();
    reg.Y.setZero();
  }
}

// The adaptive PBVC's estimate θ̂, started at the controller's parameters, and its adaptation gain
// Γ = γ diag((upper − lower)²): one γ for parameters of any unit, each scaled by its own range.
template <class Model>
struct Adaptation {
  ThetaVec<Model> theta_hat, theta_nominal, gamma;

  void start(const typename Model::Params& P, double adaptation_gain) noexcept {
    theta_nominal = uncertain_values<Model>(P);
    theta_hat = theta_nominal;
    for (int k = 0; k < Model::uncertain_count; ++k) {
      const double range = Model::uncertain_upper[k] - Model::uncertain_lower[k];
      gamma(k) = adaptation_gain * range * range;
    }
  }

  // Q̂sr ṙ − Qsr(θ0) ṙ = Y (θ̂ − θ0): what eq. (19)'s us gains from the estimate.
  Vec<Model::nu> correction(const Regressor<Model>& reg) const noexcept { return reg.Y * (theta_hat - theta_nominal); }

  // θ̂' = −Γ Yᵀ νs (the paper's −γ Yc2ᵀ Ds νs, since Y = Dsᵀ Yc2), over one control period h with
  // the regressor held (as us is), then projected onto the bounds. The projection only moves θ̂
  // towards the box the true θ lies in, so it never increases ½ θ̃ᵀ Γ⁻¹ θ̃.
  void adapt(const Regressor<Model>& reg, const Vec<Model::nv>& v, double h) noexcept {
    const auto nus = v.template head<Model::nu>();
    const ThetaVec<Model> rate = -(gamma.cwiseProduct(reg.Y.transpose() * nus));
    for (int k = 0; k < Model::uncertain_count; ++k)
      theta_hat(k) = std::clamp(theta_hat(k) + h * rate(k), Model::uncertain_lower[k], Model::uncertain_upper[k]);
  }
};

// η ≥ σ̄[Q̃sr(r, q̇)] at (q, v) for every θ in the bounds: Q̃sr = Σk (θk − θ̂k) ∂Qsr/∂θk, so
// σ̄ ≤ ‖Q̃sr‖_F ≤ Σk max(upper_k − θ̂k, θ̂k − lower_k) ‖∂Qsr/∂θk‖_F. Evaluated at the state, this bound
// holds pointwise, which is all Sec. IV-D's argument needs, and it needs no bound on q̇ (Qsr grows
// with the velocities, so no constant η over the shape bounds alone exists).
template <class Model>
double sliding_gain_bound(const Regressor<Model>& reg, const ThetaVec<Model>& theta_hat) noexcept {
  double eta = 0;
  for (int k = 0; k < Model::uncertain_count; ++k) {
    const double worst = std::max(Model::uncertain_upper[k] - theta_hat(k), theta_hat(k) - Model::uncertain_lower[k]);
    eta += std::max(0.0, worst) * reg.dQ[k].norm();
  }
  return eta;
}

// The robust PBSC's term of Sec. IV-D, −η‖ṙ‖ sgn(νs), added to eq. (19)'s us. For a vector νs,
// sgn(νs) = νs/‖νs‖, so νsᵀ(η‖ṙ‖ sgn νs) = η‖ṙ‖‖νs‖ ≥ |νsᵀ Q̃sr ṙ|: the energy leak is absorbed.
// Once r has settled (‖ṙ‖∞ ≤ eps_dr, the section's "once ṙ = 0") the discontinuous sgn is replaced
// by the smooth sat(νs/φ) = νs/max(‖νs‖, φ), so that νs → 0 reaches the manifold of eq. (26).
// Returns the sliding term's magnitude η‖ṙ‖.
template <class Model>
double add_sliding_term(double eta, const Vec<Model::nv>& v, double eps_dr, double layer, Vec<Model::nu>& us) noexcept {
  const auto nus = v.template head<Model::nu>();
  const auto rdot = v.template tail<Model::nr>();
  const double magnitude = eta * rdot.norm();
  const double norm = nus.norm();
  const bool settled = rdot.template lpNorm<Eigen::Infinity>() <= eps_dr;
  const double denominator = settled ? std::max(norm, layer) : norm;
  if (magnitude > 0 && denominator > 0) us -= (magnitude / denominator) * nus;
  return magnitude;
}

}  // namespace pcdgen
