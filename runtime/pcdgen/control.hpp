// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The passivity-based control laws of Sec. IV, the cancellation baseline of Sec. IV-D (eq. 32) and
// the actuator allocation, generic over a generated Model. All allocation-free.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <Eigen/LU>
#include <Eigen/SVD>

#include "pcdgen/dynamics.hpp"

namespace pcdgen {

template <class Model>
struct ControlOutput {
  Vec<Model::nu> us;
  Vec<Model::nr> ur;
  Vec<Model::ni> u;  // actuator inputs
};

// A diagonal gain (Gains::bs, kp, kd) as a vector, for Eigen's vectorised expressions.
template <std::size_t N>
Eigen::Map<const Vec<static_cast<int>(N)>> diagonal_gain(const std::array<double, N>& gain) noexcept {
  return Eigen::Map<const Vec<static_cast<int>(N)>>(gain.data());
}

// eq. (19): us = Qsr ṙ − bs νs − Dsᵀ (∂ϕs/∂s)ᵀ.
template <class Model>
void control_us(const typename Model::Gains& G, const Vec<Model::nv>& v, const Workspace<Model>& w,
                const Vec<Model::ns>& grad_phi, Vec<Model::nu>& us) noexcept {
  const auto nus = v.template head<Model::nu>();
  const auto rdot = v.template tail<Model::nr>();
  pattern_times(w.terms.Qsr, rdot, us);
  Vec<Model::nu> Dst_grad;
  pattern_transpose_times(w.kin.Ds, grad_phi, Dst_grad);
  us -= diagonal_gain(G.bs).cwiseProduct(nus) + Dst_grad;
}

// r_i − reference for the shape coordinate i of q; where r_i is an angle, the difference to the
// reference's nearest 2π-equivalent (wrapped_difference).
template <class Model>
double shape_error(const Vec<Model::n>& q, int i, double reference) noexcept {
  const double r = q(Model::ns + i);
  return Model::r_is_angle[i] ? wrapped_difference(r, reference) : r - reference;
}

// eq. (24): ur = Qrs νs + Hr r̈o + Qr ṙo − kd(ṙ − ṙo) − kp(r − ro). Angles: r − ro wrapped.
template <class Model>
void control_ur_pbvc(const typename Model::Gains& G, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                     const Workspace<Model>& w, const Vec<Model::nr>& ro, const Vec<Model::nr>& dro,
                     const Vec<Model::nr>& ddro, Vec<Model::nr>& ur) noexcept {
  const auto nus = v.template head<Model::nu>();
  const auto rdot = v.template tail<Model::nr>();
  Vec<Model::nr> Hr_ddro, Qr_dro;
  pattern_times(w.terms.Qrs, nus, ur);
  pattern_times(w.terms.Hr, ddro, Hr_ddro);
  pattern_times(w.terms.Qr, dro, Qr_dro);
  ur += Hr_ddro + Qr_dro;
  for (int i = 0; i < Model::nr; ++i) ur(i) -= G.kd[i] * (rdot(i) - dro(i)) + G.kp[i] * shape_error<Model>(q, i, ro(i));
}

// eq. (25): ur = Qrs νs − kd ṙ − kp(r − rσ). rσ is used as given (the supervisor picks the
// 2π-equivalent), so a switch really drives r to it.
template <class Model>
void control_ur_pbsc(const typename Model::Gains& G, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                     const Workspace<Model>& w, const Vec<Model::nr>& r_sigma, Vec<Model::nr>& ur) noexcept {
  const auto nus = v.template head<Model::nu>();
  const auto rdot = v.template tail<Model::nr>();
  pattern_times(w.terms.Qrs, nus, ur);
  const auto r = q.template tail<Model::nr>();
  ur -= diagonal_gain(G.kd).cwiseProduct(rdot) + diagonal_gain(G.kp).cwiseProduct(r - r_sigma);
}

// The commanded accelerations w of the cancellation baseline (eq. 32), ours, not the paper's (it
// gives eq. 32 only up to w; docs/design.md): like for like with PBVC,
//   w_s = −bs νs − Dsᵀ(∂ϕs/∂s)ᵀ                  eq. (19)'s damping and potential as an acceleration,
//   w_r = r̈o − kd(ṙ − ṙo) − kp(r − ro)          the PBVC reference of eq. (24), r − ro wrapped,
// so that with exact parameters the closed loop is ν̇s = −bs νs − Dsᵀ∇ϕs and r tracks ro.
template <class Model>
void cancellation_accelerations(const typename Model::Gains& G, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                                const Workspace<Model>& w, const Vec<Model::ns>& grad_phi, const Vec<Model::nr>& ro,
                                const Vec<Model::nr>& dro, const Vec<Model::nr>& ddro, Vec<Model::nv>& acc) noexcept {
  const auto nus = v.template head<Model::nu>();
  const auto rdot = v.template tail<Model::nr>();
  auto ws = acc.template head<Model::nu>();
  auto wr = acc.template tail<Model::nr>();
  pattern_transpose_times(w.kin.Ds, grad_phi, ws);
  for (int i = 0; i < Model::nu; ++i) ws(i) = -G.bs[i] * nus(i) - ws(i);
  for (int i = 0; i < Model::nr; ++i)
    wr(i) = ddro(i) - G.kd[i] * (rdot(i) - dro(i)) - G.kp[i] * shape_error<Model>(q, i, ro(i));
}

// eq. (32), the feedback-linearising baseline of Sec. IV-D: [us; ur] = Q̂ v − δ + Ĥ w, Ĥ = diag(Hs, Hr),
// Q̂ = [Qs Qsr; Qrs Qr], both of the controller's (nominal) parameters at the measured state (in w).
// δ is compensated by allocate(), as for PBVC; here [us; ur] = Q̂ v + Ĥ w. With exact parameters and
// an exact allocation, eqs. (9)-(10) give v̇ = w; with wrong ones every term is off (the paper's point).
template <class Model>
void control_cancellation(const typename Model::Gains& G, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                          const Workspace<Model>& w, const Vec<Model::ns>& grad_phi, const Vec<Model::nr>& ro,
                          const Vec<Model::nr>& dro, const Vec<Model::nr>& ddro, Vec<Model::nu>& us,
                          Vec<Model::nr>& ur) noexcept {
  Vec<Model::nv> acc;
  cancellation_accelerations<Model>(G, q, v, w, grad_phi, ro, dro, ddro, acc);
  const auto nus = v.template head<Model::nu>();
  const auto rdot = v.template tail<Model::nr>();
  pattern_times(w.terms.Hs, acc.template head<Model::nu>(), us);
  pattern_times_add<1>(w.terms.Qs, nus, us);
  pattern_times_add<1>(w.terms.Qsr, rdot, us);
  pattern_times(w.terms.Hr, acc.template tail<Model::nr>(), ur);
  pattern_times_add<1>(w.terms.Qrs, nus, ur);
  pattern_times_add<1>(w.terms.Qr, rdot, ur);
}

// u solving SᵀB u = rhs by the runtime's factorisations, for systems whose SᵀB the generator did
// not split into small blocks: LU when square, the SVD's least squares otherwise.
template <class Model>
unsigned factorised_allocation(const Workspace<Model>& w, const Vec<Model::nv>& rhs,
                               ControlOutput<Model>& out) noexcept {
  const Mat<Model::nv, Model::ni> StB = w.StB.dense();
  if constexpr (Model::nv == Model::ni) {
    // Square (the usual case: as many inputs as admissible velocities): LU with partial
    // pivoting; a pivot tiny against the largest one means SᵀB is (nearly) singular.
    const Eigen::PartialPivLU<Mat<Model::nv, Model::ni>> lu(StB);
    const auto pivots = lu.matrixLU().diagonal().cwiseAbs();
    if (!(pivots.minCoeff() > 1e-12 * std::max(1.0, pivots.maxCoeff()))) {
      out.u.setZero();
      return status_singular_allocation;
    }
    out.u = lu.solve(rhs);
  } else {
    const Eigen::JacobiSVD<Mat<Model::nv, Model::ni>> svd(StB, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const auto sv = svd.singularValues();
    const int rank_needed = Model::nv < Model::ni ? Model::nv : Model::ni;
    if (sv.size() == 0 || !(sv(rank_needed - 1) > 1e-12 * std::max(1.0, sv(0)))) {
      out.u.setZero();
      return status_singular_allocation;
    }
    out.u = svd.solve(rhs);
  }
  return all_finite(out.u) ? status_ok : status_non_finite;
}

// u solving Sᵀ(B u + τ0 − ∂V/∂q) = [us; ur] (eq. 12): exact when SᵀB is square, least squares
// otherwise. Known forces (τ0, the potential) are compensated, the δ terms of eqs. (19), (24).
// w holds the terms at q (evaluate_terms).
template <class Model>
unsigned allocate(const typename Model::Params& P, const Vec<Model::n>& q, const Workspace<Model>& w,
                  ControlOutput<Model>& out) noexcept {
  Vec<Model::nv> rhs;
  rhs.template head<Model::nu>() = out.us;
  rhs.template tail<Model::nr>() = out.ur;
  rhs -= w.f0;  // Sᵀ(τ0 − ∂V/∂q)
  if constexpr (Model::allocation_by_blocks) {
    // Generated block inverses: the singularity test is |det| against the Hadamard bound.
    Vec<Model::allocation_blocks> det, bound;
    Model::allocation_solve(P, q, rhs, out.u, det, bound);
    for (int k = 0; k < Model::allocation_blocks; ++k)
      if (!(std::abs(det(k)) > 1e-12 * bound(k))) {
        out.u.setZero();
        return status_singular_allocation;
      }
    return all_finite(out.u) ? status_ok : status_non_finite;
  } else {
    return factorised_allocation<Model>(w, rhs, out);  // not instantiated for block inverses
  }
}

}  // namespace pcdgen
