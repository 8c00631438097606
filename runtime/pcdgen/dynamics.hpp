// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The decomposed dynamics (9)-(10) as an ODE in x = (q, v), v = [νs; ṙ]:
//   q̇ = S(r) v (eq. 6),   diag(Hs, Hr) v̇ = Sᵀτ − Q v (eqs. 9-11, Q evaluated at q̇ = S v).
// The constraint As ṡ = As Ds νs = 0 holds by construction at every instant.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <Eigen/Cholesky>

#include "pcdgen/angles.hpp"

#include <cstring>
#include <type_traits>

namespace pcdgen {

// The generated ParameterTerms (1/H_ii of the pivots of the parameters alone) at the last P asked
// for, with the checks of those pivots: computed again only when P's bytes differ from that P's,
// so a run, or the evaluations of one RK4 step, compute them once. Equal bytes are the same
// parameters; unequal bytes of equal values (−0 and +0) only compute them again.
template <class Model>
struct ParameterTermsCache {
  using Params = typename Model::Params;
  static_assert(std::is_trivially_copyable_v<Params>, "Params is compared by its bytes");
  typename Model::ParameterTerms terms;
  // The bytes of the P the terms are of. A byte array rather than a Params: GCC 12 then sees the
  // copy's true destination (with a Params, inlined into a caller it took one member for it and
  // warned of an overflow).
  unsigned char of[sizeof(Params)];
  DiagonalDynamicsCheck checks;  // of the pivots terms inverts; an evaluation starts from them
  bool valid = false;

  const typename Model::ParameterTerms& at(const Params& P) noexcept {
    if constexpr (Model::uses_parameter_terms) {
      if (!valid || std::memcmp(of, &P, sizeof(Params)) != 0) {
        checks = DiagonalDynamicsCheck{};
        Model::parameter_terms(P, terms, checks);
        std::memcpy(of, &P, sizeof(Params));
        valid = true;
      }
    }
    return terms;
  }
};

// The terms one evaluation of the dynamics writes (the matrices by their nonzeros alone).
template <class Model>
struct Workspace {
  typename Model::Kinematics kin;
  typename Model::DynamicTerms terms;
  typename Model::ActuationMatrix B;
  Vec<Model::n> tau0, dV, dq;
  typename Model::AllocationMatrix StB;  // SᵀB
  Vec<Model::nv> f0;                     // Sᵀ(τ0 − ∂V/∂q)
  typename Model::AngleTrig trig;        // the angles' sin and cos at that state
  ParameterTermsCache<Model> constants;  // what diagonal_dynamics() takes of P alone
};

// Relative pivot threshold below which Hs or Hr count as singular.
inline constexpr double singular_tolerance = 1e-10;

// The singularity test of a diagonal Hs or Hr: every pivot above singular_tolerance times
// `largest`, max(1, the largest |pivot|), i.e. the smallest pivot above it. A NaN fails it.
inline bool pivots_regular(double smallest, double largest) noexcept { return smallest > singular_tolerance * largest; }

// The same test over stored pivots, as Eigen's vectorised reductions: it runs at every evaluation
// of the dynamics from stored terms.
template <class Pivots>
bool pivots_regular(const Eigen::MatrixBase<Pivots>& pivots) noexcept {
  if (pivots.size() == 0) return true;
  const double largest = std::max(1.0, pivots.cwiseAbs().maxCoeff());
  return (pivots.array() > singular_tolerance * largest).all();  // false for a NaN
}

// H x = f for the symmetric positive definite Hs or Hr, stored by its pattern.
template <int N, bool Diagonal, const auto& Pattern, class F, class X>
unsigned solve_spd(const PatternMatrix<N, N, Pattern>& H, const F& f, X&& x) noexcept {
  if constexpr (N == 0) {
    return status_ok;
  } else if constexpr (Diagonal) {
    // Known diagonal at generation: no factorisation. A structurally zero pivot is singular.
    if constexpr (Pattern.size() < static_cast<std::size_t>(N)) {
      x.setZero();
      return status_singular_inertia;
    } else {
      // Row-major with N entries: entry k is (k, k). Eigen's vectorised reductions and quotient.
      static_assert(row_major<Pattern>());
      const Eigen::Map<const Vec<N>> pivots(H.values.data());
      if (!pivots_regular(pivots)) {
        x.setZero();
        return status_singular_inertia;
      }
      x = f.cwiseQuotient(pivots);
      return all_finite(x) ? status_ok : status_non_finite;
    }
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
    return all_finite(x) ? status_ok : status_non_finite;
  }
}

// Evaluates every term of the dynamics at (q, v) into w: the angles' sin and cos, kinematics,
// q̇ = S v (in w.dq), the dynamic terms, B, τ0, ∂V/∂q, SᵀB and Sᵀ(τ0 − ∂V/∂q), with the generated
// state_terms(), which shares every common subexpression among all of them and reads the angles'
// sin and cos from w.trig.
template <class Model>
void evaluate_terms(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                    Workspace<Model>& w) noexcept {
  angle_trig<Model>(q, w.trig);
  Model::state_terms(P, w.trig, q, v, w.kin, w.dq, w.terms, w.B, w.tau0, w.dV, w.StB, w.f0);
}

// f − Q v, Q = [Qs Qsr; Qrs Qr] of the dynamic terms d, in place.
template <class Model>
void subtract_coupling(const Vec<Model::nv>& v, Vec<Model::nv>& f, const typename Model::DynamicTerms& d) noexcept {
  constexpr int nu = Model::nu, nr = Model::nr;
  const auto nus = v.template head<nu>();
  const auto rdot = v.template tail<nr>();
  auto fs = f.template head<nu>();
  auto fr = f.template tail<nr>();
  pattern_times_add<-1>(d.Qs, nus, fs);
  pattern_times_add<-1>(d.Qsr, rdot, fs);
  pattern_times_add<-1>(d.Qrs, nus, fr);
  pattern_times_add<-1>(d.Qr, rdot, fr);
}

// v̇ from diag(Hs, Hr) v̇ = f − Q v, eqs. (9)-(10), with the dynamic terms d at (q, v) and the
// projected forces f = [us; ur] (eq. 12), which it overwrites with f − Q v.
template <class Model>
unsigned accelerations_from(const Vec<Model::nv>& v, Vec<Model::nv>& f, const typename Model::DynamicTerms& d,
                            Vec<Model::nv>& dv) noexcept {
  constexpr int nu = Model::nu, nr = Model::nr;
  subtract_coupling<Model>(v, f, d);
  auto fs = f.template head<nu>();
  auto fr = f.template tail<nr>();
  unsigned status = solve_spd<nu, Model::Hs_diagonal>(d.Hs, fs, dv.template head<nu>());
  status |= solve_spd<nr, Model::Hr_diagonal>(d.Hr, fr, dv.template tail<nr>());
  return status;
}

// v̇ from diag(Hs, Hr) v̇ = [us; ur] − Q v, eqs. (9)-(10), with the dynamic terms d at (q, v).
template <class Model>
unsigned accelerations(const Vec<Model::nv>& v, const Vec<Model::nu>& us, const Vec<Model::nr>& ur,
                       const typename Model::DynamicTerms& d, Vec<Model::nv>& dv) noexcept {
  // [us; ur] by blocks: Eigen's comma initializer, once inlined, trips GCC 12's -Warray-bounds on
  // blocks of one entry (the coin's).
  Vec<Model::nv> f;
  f.template head<Model::nu>() = us;
  f.template tail<Model::nr>() = ur;
  return accelerations_from<Model>(v, f, d, dv);
}

// The status of a finished evaluation: q̇ = S v must be finite too (v̇ is checked by the solves).
template <int N>
unsigned with_finite_velocity(unsigned status, const Vec<N>& dq) noexcept {
  return all_finite(dq) ? status : status | status_non_finite;
}

// The status of the generated diagonal_dynamics() from the checks its body made: Hs's and Hr's
// pivots are tested as solve_spd tests them (a singular block's v̇ is set to zero), then q̇ and v̇
// must be finite.
template <class Model>
unsigned diagonal_dynamics_status(const DiagonalDynamicsCheck& check, Vec<Model::nv>& dv) noexcept {
  constexpr int nu = Model::nu, nr = Model::nr;
  unsigned status = status_ok;
  bool dv_finite = check.dv_finite;
  if (!pivots_regular(check.hs_smallest, check.hs_largest)) {
    dv.template head<nu>().setZero();
    status |= status_singular_inertia;
  }
  if (!pivots_regular(check.hr_smallest, check.hr_largest)) {
    dv.template tail<nr>().setZero();
    status |= status_singular_inertia;
  }
  if (status != status_ok) dv_finite = all_finite(dv);  // a block was zeroed
  if (!dv_finite) status |= status_non_finite;
  if (!check.dq_finite) status |= status_non_finite;
  return status;
}

// q̇ and v̇ for inputs u with every term (kinematics, dynamic terms, B, τ0, ∂V/∂q) already in w at
// (q, v): generalized forces τ = B u + τ0 − ∂V/∂q, projected controls Sᵀτ (eq. 12). The
// simulator's first RK4 stage is at the state the control step has just evaluated (with the
// same P).
template <class Model>
unsigned reduced_dynamics_evaluated([[maybe_unused]] const typename Model::Params& P, const Vec<Model::nv>& v,
                                    const Vec<Model::ni>& u, Vec<Model::n>& dq, Vec<Model::nv>& dv,
                                    Workspace<Model>& w) noexcept {
  Vec<Model::nv> f;  // Sᵀτ = SᵀB u + Sᵀ(τ0 − ∂V/∂q), eq. (12)
  f = w.f0;
  pattern_times_add<1>(w.StB, u, f);
  dq = w.dq;
  if constexpr (Model::diagonal_inertia && Model::constant_pivots) {
    // Every pivot of P alone: v̇ = (f − Q v) · 1/H_ii from the parameter terms, whose pivots were
    // tested once for P, as diagonal_dynamics() does.
    subtract_coupling<Model>(v, f, w.terms);
    dv = f.cwiseProduct(w.constants.at(P).inverse_pivot);
    DiagonalDynamicsCheck check = w.constants.checks;
    check.dv_finite = all_finite(dv);
    check.dq_finite = all_finite(dq);
    return diagonal_dynamics_status<Model>(check, dv);
  } else {
    return with_finite_velocity(accelerations_from<Model>(v, f, w.terms, dv), dq);
  }
}

// reduced_dynamics() below with w.constants already at P and the angles' sin and cos at q given
// (trig): what an RK4 step runs for its stages after one lookup of the parameter terms.
template <class Model>
unsigned stage_dynamics(const typename Model::Params& P, const typename Model::AngleTrig& trig, const Vec<Model::n>& q,
                        const Vec<Model::nv>& v, const Vec<Model::ni>& u, Vec<Model::n>& dq, Vec<Model::nv>& dv,
                        [[maybe_unused]] Workspace<Model>& w) noexcept {
  if constexpr (Model::diagonal_inertia) {
    DiagonalDynamicsCheck check = w.constants.checks;
    Model::diagonal_dynamics(P, w.constants.terms, trig, q, v, u, dq, dv, check);
    return diagonal_dynamics_status<Model>(check, dv);
  } else {
    Vec<Model::nv> f;  // Sᵀτ, eq. (12)
    Model::stage_terms(P, trig, q, v, u, dq, w.terms, f);
    return with_finite_velocity(accelerations_from<Model>(v, f, w.terms, dv), dq);
  }
}

// q̇ and v̇ for inputs u at (q, v): what an RK4 stage evaluates. It writes at most w.terms and, for
// a P other than the last one, w.constants; w's kinematics, q̇, B, τ0, ∂V/∂q, SᵀB and f0 keep the
// values of the last evaluate_terms() (the sample's state), and nothing reads them within a step.
// With Hs and Hr diagonal, the generated diagonal_dynamics() computes v̇ in one body; otherwise
// stage_terms() gives the terms and v̇ is solved here.
template <class Model>
unsigned reduced_dynamics(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                          const Vec<Model::ni>& u, Vec<Model::n>& dq, Vec<Model::nv>& dv,
                          Workspace<Model>& w) noexcept {
  w.constants.at(P);
  typename Model::AngleTrig trig;
  angle_trig<Model>(q, trig);
  return stage_dynamics<Model>(P, trig, q, v, u, dq, dv, w);
}

// q̇ and v̇ for given projected controls (us, ur) of eq. (12), i.e. eqs. (9)-(10) driven directly:
// with Hs and Hr diagonal, the generated body for given projected controls, Sᵀτ = [us; ur].
template <class Model>
unsigned reduced_dynamics_projected(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                                    const Vec<Model::nu>& us, const Vec<Model::nr>& ur, Vec<Model::n>& dq,
                                    Vec<Model::nv>& dv, [[maybe_unused]] Workspace<Model>& w) noexcept {
  typename Model::AngleTrig trig;
  angle_trig<Model>(q, trig);
  if constexpr (Model::diagonal_inertia) {
    const typename Model::ParameterTerms& c = w.constants.at(P);
    DiagonalDynamicsCheck check = w.constants.checks;
    Model::diagonal_dynamics_projected(P, c, trig, q, v, us, ur, dq, dv, check);
    return diagonal_dynamics_status<Model>(check, dv);
  } else {
    Vec<Model::nv> unused_forces;
    Model::stage_terms(P, trig, q, v, Vec<Model::ni>::Zero(), dq, w.terms, unused_forces);
    return with_finite_velocity(accelerations<Model>(v, us, ur, w.terms, dv), dq);
  }
}

}  // namespace pcdgen
