#pragma once
// The decomposed dynamics (9)-(10) as an ODE in x = (q, v), v = [νs; ṙ]:
//   q̇ = S(r) v (eq. 6),   diag(Hs, Hr) v̇ = Sᵀτ − Q v (eqs. 9-11, Q evaluated at q̇ = S v).
// The constraint As ṡ = As Ds νs = 0 holds by construction at every instant.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <Eigen/Cholesky>

namespace pcdgen {

// The terms one evaluation of the dynamics writes (the matrices by their nonzeros alone).
template <class Model>
struct Workspace {
  typename Model::Kinematics kin;
  typename Model::DynamicTerms terms;
  typename Model::ActuationMatrix B;
  Vec<Model::n> tau0, dV, dq;
  typename Model::AllocationMatrix StB;  // SᵀB
  Vec<Model::nv> f0;                     // Sᵀ(τ0 − ∂V/∂q)
};

// Relative pivot threshold below which Hs or Hr count as singular.
inline constexpr double singular_tolerance = 1e-10;

// H x = f for the symmetric positive definite Hs or Hr, stored by its pattern.
template <int N, bool Diagonal, const auto& Pattern>
unsigned solve_spd(const PatternMatrix<N, N, Pattern>& H, const Vec<N>& f, Vec<N>& x) noexcept {
  if constexpr (N == 0) {
    return status_ok;
  } else if constexpr (Diagonal) {  // known diagonal at generation: no factorisation needed
    Vec<N> D = Vec<N>::Zero();      // a structurally zero diagonal entry stays 0: singular
    for (std::size_t k = 0; k < Pattern.size(); ++k) D(Pattern[k].row) = H.values[k];
    if (!(D.minCoeff() > singular_tolerance * std::max(1.0, D.cwiseAbs().maxCoeff()))) {
      x.setZero();
      return status_singular_inertia;
    }
    x = f.cwiseQuotient(D);
    return x.allFinite() ? status_ok : status_non_finite;
  } else {
    const Mat<N, N> dense = H.dense();
    const Eigen::LDLT<Mat<N, N>> ldlt(dense);
    const auto D = ldlt.vectorD();
    const double scale = std::max(1.0, dense.cwiseAbs().maxCoeff());
    if (ldlt.info() != Eigen::Success || !(D.minCoeff() > singular_tolerance * scale)) {
      x.setZero();
      return status_singular_inertia;
    }
    x = ldlt.solve(f);
    return x.allFinite() ? status_ok : status_non_finite;
  }
}

// Evaluates every term of the dynamics at (q, v) into w: kinematics, q̇ = S v (in w.dq), the
// dynamic terms, B, τ0, ∂V/∂q, SᵀB and Sᵀ(τ0 − ∂V/∂q), with the generated state_terms(), which
// shares each sin and cos among all of them.
template <class Model>
void evaluate_terms(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                    Workspace<Model>& w) noexcept {
  Model::state_terms(P, q, v, w.kin, w.dq, w.terms, w.B, w.tau0, w.dV, w.StB, w.f0);
}

// v̇ from diag(Hs, Hr) v̇ = [us; ur] − Q v, eqs. (9)-(10), with the terms already in w; q̇ = S v.
template <class Model>
unsigned accelerations(const Vec<Model::nv>& v, const Vec<Model::nu>& us, const Vec<Model::nr>& ur,
                       const Workspace<Model>& w, Vec<Model::n>& dq, Vec<Model::nv>& dv) noexcept {
  constexpr int nu = Model::nu, nr = Model::nr;
  const auto nus = v.template head<nu>();
  const auto rdot = v.template tail<nr>();
  Vec<nu> Qs_nu, Qsr_rdot;
  Vec<nr> Qrs_nu, Qr_rdot;
  pattern_times(w.terms.Qs, nus, Qs_nu);
  pattern_times(w.terms.Qsr, rdot, Qsr_rdot);
  pattern_times(w.terms.Qrs, nus, Qrs_nu);
  pattern_times(w.terms.Qr, rdot, Qr_rdot);
  const Vec<nu> fs = us - Qs_nu - Qsr_rdot;
  const Vec<nr> fr = ur - Qrs_nu - Qr_rdot;
  Vec<nu> as;
  Vec<nr> ar;
  unsigned status = solve_spd<nu, Model::Hs_diagonal>(w.terms.Hs, fs, as);
  status |= solve_spd<nr, Model::Hr_diagonal>(w.terms.Hr, fr, ar);
  dq = w.dq;
  dv.template head<nu>() = as;
  dv.template tail<nr>() = ar;
  if (!dq.allFinite() || !dv.allFinite()) status |= status_non_finite;
  return status;
}

// q̇ and v̇ for inputs u with every term (kinematics, dynamic terms, B, τ0, ∂V/∂q) already in w at
// (q, v): generalized forces τ = B u + τ0 − ∂V/∂q, projected controls Sᵀτ (eq. 12). The
// simulator's first RK4 stage is at the state the control step has just evaluated.
template <class Model>
unsigned reduced_dynamics_evaluated(const Vec<Model::nv>& v, const Vec<Model::ni>& u, Vec<Model::n>& dq,
                                    Vec<Model::nv>& dv, Workspace<Model>& w) noexcept {
  Vec<Model::nv> f;  // Sᵀτ = SᵀB u + Sᵀ(τ0 − ∂V/∂q), eq. (12)
  pattern_times(w.StB, u, f);
  f += w.f0;
  return accelerations<Model>(v, f.template head<Model::nu>(), f.template tail<Model::nr>(), w, dq, dv);
}

// q̇ and v̇ for inputs u at (q, v).
template <class Model>
unsigned reduced_dynamics(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                          const Vec<Model::ni>& u, Vec<Model::n>& dq, Vec<Model::nv>& dv,
                          Workspace<Model>& w) noexcept {
  evaluate_terms<Model>(P, q, v, w);
  return reduced_dynamics_evaluated<Model>(v, u, dq, dv, w);
}

// q̇ and v̇ for given projected controls (us, ur) of eq. (12), i.e. eqs. (9)-(10) driven directly.
template <class Model>
unsigned reduced_dynamics_projected(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                                    const Vec<Model::nu>& us, const Vec<Model::nr>& ur, Vec<Model::n>& dq,
                                    Vec<Model::nv>& dv, Workspace<Model>& w) noexcept {
  evaluate_terms<Model>(P, q, v, w);
  return accelerations<Model>(v, us, ur, w, dq, dv);
}

}  // namespace pcdgen
