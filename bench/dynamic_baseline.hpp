#pragma once
// time_: the speed baseline for bench/step_bench.cpp. A generic *run-time* implementation of one
// controller + dynamics step of the passive configuration decomposition, with dynamic-size Eigen
// and no symbolic knowledge: the only model inputs are numeric callbacks for M(q) (eq. 8), As(q)
// (eq. 3), the actuation B(q), τ0(q), ∂V/∂q and ∇ϕs(s). Everything else is computed at run time:
//   Ds      null space of As by a column-pivoting Householder QR of Asᵀ (orthonormal at q),
//   β, S    eqs. (7), (6),
//   C       Christoffel symbols from central differences of M, C_ij = Σ_k ½(∂M_ij/∂q_k +
//           ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k (2n evaluations of M),
//   Ṡ       central difference of S along q̇,
//   Hs..Qr  blocks of SᵀMS and Sᵀ(MṠ + CS) (eq. 11),
//   us, ur  eq. (19) and eq. (25) (PBSC PD form, rσ given),
//   u       least squares SᵀB u = [us; ur] − Sᵀ(τ0 − ∂V/∂q) (eq. 12, complete orthogonal decomp.),
//   v̇       diag(Hs, Hr)⁻¹(Sᵀτ − Q v) (eqs. 9-10).
// Workspaces are sized once, so the step does (almost) no heap allocation; it is meant to be a
// reasonable straightforward implementation, not a deliberately slow one.
//
// The Ds basis differs from the generated one (QR vs symbolic), so νs differs; the physical
// acceleration q̈ = S v̇ + Ṡ v and ur (eq. 25, since Qrs νs does not depend on the Ds basis, by the
// M-orthogonality SrᵀM[Ds; 0] = 0) do not. check_against_generated() compares those.
//
// A smooth Ds field is needed for Ṡ: recomputing the QR at q ± εq̇ can flip Householder signs or
// column pivots (the formation's As rows all have unit norm: the pivot order is decided by
// rounding). So the QR basis Ds0 at q is carried to the neighbours by the projection onto
// null(As(q')): Ds(q') = (I − As'ᵀ(As'As'ᵀ)⁻¹As') Ds0, which is smooth and equals Ds0 at q.
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "pcdgen/simulation.hpp"

namespace pcdgen::bench::baseline {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A system described only by numbers at run time.
struct System {
  std::string name;
  int n = 0, ns = 0, nr = 0, p = 0, ni = 0;
  std::function<void(const VectorXd& q, MatrixXd& M)> inertia;                    // n × n
  std::function<void(const VectorXd& q, MatrixXd& As)> constraint;                // p × ns
  std::function<void(const VectorXd& q, MatrixXd& B, VectorXd& tau0)> actuation;  // n × ni, n
  std::function<void(const VectorXd& q, VectorXd& dV)> potential_gradient;        // n
  std::function<void(const VectorXd& q, VectorXd& grad)> phi_s_gradient;          // ns
  VectorXd bs, kp, kd;                                                            // diagonal gains of eqs. (19), (25)
  int nu() const { return ns - p; }
  int nv() const { return ns - p + nr; }
};

// Wraps a generated Model's numeric functions (copying fixed-size results into MatrixXd).
template <class Model>
System make_system(const typename Model::Params& P, const typename Model::Gains& G) {
  constexpr int n = Model::n, ns = Model::ns, nr = Model::nr, p = Model::p, ni = Model::ni, nu = Model::nu;
  System sys;
  sys.name = Model::name;
  sys.n = n, sys.ns = ns, sys.nr = nr, sys.p = p, sys.ni = ni;
  sys.inertia = [P](const VectorXd& q, MatrixXd& M) {
    const Vec<n> qf = q;
    Mat<n, n> Mf;
    Model::inertia(P, qf, Mf);
    M = Mf;
  };
  sys.constraint = [P](const VectorXd& q, MatrixXd& As) {
    const Vec<n> qf = q;
    typename Model::ConstraintMatrix Af;
    Model::constraint(P, qf, Af);
    As = Af.dense();
  };
  sys.actuation = [P](const VectorXd& q, MatrixXd& B, VectorXd& tau0) {
    const Vec<n> qf = q;
    typename Model::ActuationMatrix Bf;
    Vec<n> t0;
    Model::actuation(P, qf, Bf, t0);
    B = Bf.dense();
    tau0 = t0;
  };
  sys.potential_gradient = [P](const VectorXd& q, VectorXd& dV) {
    const Vec<n> qf = q;
    Vec<n> d;
    Model::potential_gradient(P, qf, d);
    dV = d;
  };
  sys.phi_s_gradient = [P, G](const VectorXd& q, VectorXd& grad) {
    const Vec<n> qf = q;
    Vec<ns> g;
    Model::phi_s_gradient(P, G, qf, g);
    grad = g;
  };
  sys.bs.resize(nu), sys.kp.resize(nr), sys.kd.resize(nr);
  for (int i = 0; i < nu; ++i) sys.bs(i) = G.bs[i];
  for (int i = 0; i < nr; ++i) sys.kp(i) = G.kp[i], sys.kd(i) = G.kd[i];
  return sys;
}

// The decomposition at one state (q, v): what the generated Kinematics + DynamicTerms hold.
struct Terms {
  MatrixXd Ds, beta, S, Sdot, M, C, H, Q;  // H = SᵀMS, Q = Sᵀ(MṠ + CS)
  VectorXd dq;                             // q̇ = S v
};

struct Workspace {
  Terms t;
  MatrixXd As, Qfull, Ds0, Mx, Asx, Dsx, betax, Sp, Sm, AAt, AD, M1D, MS, DtM1D, DtM2, StB, B;
  std::vector<MatrixXd> dM;  // ∂M/∂q_k
  VectorXd qx, tau0, dV, tau, f, grad, rhs;
  Eigen::ColPivHouseholderQR<MatrixXd> qr;
  Eigen::LDLT<MatrixXd> ldlt_beta, ldlt_AAt, ldlt_s, ldlt_r;
  Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod;
  explicit Workspace(const System& s)
      : As(s.p, s.ns),
        Qfull(s.ns, s.ns),
        Ds0(s.ns, s.nu()),
        Mx(s.n, s.n),
        Asx(s.p, s.ns),
        Dsx(s.ns, s.nu()),
        betax(s.ns, s.nr),
        Sp(s.n, s.nv()),
        Sm(s.n, s.nv()),
        AAt(s.p, s.p),
        AD(s.p, s.nu()),
        M1D(s.ns, s.nu()),
        MS(s.n, s.nv()),
        DtM1D(s.nu(), s.nu()),
        DtM2(s.nu(), s.nr),
        StB(s.nv(), s.ni),
        B(s.n, s.ni),
        dM(s.n, MatrixXd(s.n, s.n)),
        qx(s.n),
        tau0(s.n),
        dV(s.n),
        tau(s.n),
        f(s.nv()),
        grad(s.ns),
        rhs(s.nv()),
        qr(s.ns, s.p),
        ldlt_beta(s.nu()),
        ldlt_AAt(s.p),
        ldlt_s(s.nu()),
        ldlt_r(s.nr),
        cod(s.nv(), s.ni) {
    t.Ds.resize(s.ns, s.nu()), t.beta.resize(s.ns, s.nr), t.S.resize(s.n, s.nv()), t.Sdot.resize(s.n, s.nv());
    t.M.resize(s.n, s.n), t.C.resize(s.n, s.n), t.H.resize(s.nv(), s.nv()), t.Q.resize(s.nv(), s.nv());
    t.dq.resize(s.n);
  }
};

inline double fd_step() { return std::cbrt(std::numeric_limits<double>::epsilon()); }  // ≈ 6e-6

// Ds at q' = ws.qx from the reference basis ws.Ds0 (projection onto null(As(q'))), β (eq. 7) and S
// (eq. 6), using M(q') in M.
inline void kinematics_at(const System& s, Workspace& ws, const MatrixXd& M, const MatrixXd& As, MatrixXd& Ds,
                          MatrixXd& beta, MatrixXd& S, bool at_reference) {
  const int ns = s.ns, nu = s.nu(), nr = s.nr;
  if (at_reference) {
    Ds = ws.Ds0;
  } else {
    ws.AAt.noalias() = As * As.transpose();
    ws.ldlt_AAt.compute(ws.AAt);
    ws.AD.noalias() = As * ws.Ds0;
    ws.ldlt_AAt.solveInPlace(ws.AD);  // (AAᵀ)⁻¹ A Ds0
    Ds = ws.Ds0;
    Ds.noalias() -= As.transpose() * ws.AD;
  }
  const auto M1 = M.topLeftCorner(ns, ns);
  const auto M2 = M.topRightCorner(ns, nr);
  ws.M1D.noalias() = M1 * Ds;
  ws.DtM1D.noalias() = Ds.transpose() * ws.M1D;
  ws.DtM2.noalias() = Ds.transpose() * M2;
  ws.ldlt_beta.compute(ws.DtM1D);
  ws.ldlt_beta.solveInPlace(ws.DtM2);
  beta.noalias() = -Ds * ws.DtM2;
  S.setZero();
  S.topLeftCorner(ns, nu) = Ds;
  S.topRightCorner(ns, nr) = beta;
  S.bottomRightCorner(nr, nr).setIdentity();
}

// All terms of eqs. (6)-(11) at (q, v). Returns false if As is rank deficient.
inline bool evaluate_terms(const System& s, const VectorXd& q, const VectorXd& v, Workspace& ws) {
  const int n = s.n, nu = s.nu(), p = s.p;
  Terms& t = ws.t;
  s.inertia(q, t.M);
  s.constraint(q, ws.As);
  // Null space of As: the last ns − p columns of Q in Asᵀ P = Q R.
  ws.qr.compute(ws.As.transpose());
  if (ws.qr.rank() < p) return false;
  ws.Qfull = ws.qr.householderQ();
  ws.Ds0 = ws.Qfull.rightCols(nu);
  kinematics_at(s, ws, t.M, ws.As, t.Ds, t.beta, t.S, true);
  t.dq.noalias() = t.S * v;
  // ∂M/∂q_k by central differences, then the Christoffel form of C.
  const double h0 = fd_step();
  for (int k = 0; k < n; ++k) {
    const double h = h0 * std::max(1.0, std::abs(q(k)));
    ws.qx = q;
    ws.qx(k) = q(k) + h;
    s.inertia(ws.qx, ws.dM[k]);
    ws.qx(k) = q(k) - h;
    s.inertia(ws.qx, ws.Mx);
    ws.dM[k] -= ws.Mx;
    ws.dM[k] *= 1.0 / (2 * h);
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double c = 0;
      for (int k = 0; k < n; ++k) c += (ws.dM[k](i, j) + ws.dM[j](i, k) - ws.dM[i](j, k)) * t.dq(k);
      t.C(i, j) = 0.5 * c;
    }
  // Ṡ = d/dε S(q + ε q̇) by a central difference.
  const double speed = t.dq.lpNorm<Eigen::Infinity>();
  if (speed == 0) {
    t.Sdot.setZero();
  } else {
    const double eps = h0 * std::max(1.0, q.lpNorm<Eigen::Infinity>()) / speed;
    for (int sign = 1; sign >= -1; sign -= 2) {
      ws.qx = q + (sign * eps) * t.dq;
      s.inertia(ws.qx, ws.Mx);
      s.constraint(ws.qx, ws.Asx);
      kinematics_at(s, ws, ws.Mx, ws.Asx, ws.Dsx, ws.betax, sign > 0 ? ws.Sp : ws.Sm, false);
    }
    t.Sdot = (ws.Sp - ws.Sm) * (1.0 / (2 * eps));
  }
  // eq. (11).
  ws.MS.noalias() = t.M * t.S;
  t.H.noalias() = t.S.transpose() * ws.MS;
  ws.MS.noalias() = t.M * t.Sdot;
  ws.MS.noalias() += t.C * t.S;
  t.Q.noalias() = t.S.transpose() * ws.MS;
  return true;
}

struct Output {
  VectorXd us, ur, u;
};

// Control (eqs. 19, 25) and allocation (eq. 12) at (q, v); rσ = r_sigma. Returns a pcdgen status.
inline unsigned control(const System& s, const VectorXd& q, const VectorXd& v, const VectorXd& r_sigma, Workspace& ws,
                        Output& out) {
  const int ns = s.ns, nu = s.nu(), nr = s.nr;
  if (!evaluate_terms(s, q, v, ws)) return status_singular_allocation;
  const Terms& t = ws.t;
  const auto nus = v.head(nu);
  const auto rdot = v.tail(nr);
  s.phi_s_gradient(q, ws.grad);
  out.us.noalias() = t.Q.topRightCorner(nu, nr) * rdot;
  out.us -= s.bs.cwiseProduct(nus);
  out.us.noalias() -= t.Ds.transpose() * ws.grad;
  out.ur.noalias() = t.Q.bottomLeftCorner(nr, nu) * nus;
  out.ur -= s.kd.cwiseProduct(rdot) + s.kp.cwiseProduct(q.segment(ns, nr) - r_sigma);
  s.actuation(q, ws.B, ws.tau0);
  s.potential_gradient(q, ws.dV);
  ws.StB.noalias() = t.S.transpose() * ws.B;
  ws.rhs.head(nu) = out.us;
  ws.rhs.tail(nr) = out.ur;
  ws.tau0 -= ws.dV;
  ws.rhs.noalias() -= t.S.transpose() * ws.tau0;
  ws.cod.compute(ws.StB);
  if (ws.cod.rank() < std::min(s.nv(), s.ni)) {
    out.u.setZero(s.ni);
    return status_singular_allocation;
  }
  out.u = ws.cod.solve(ws.rhs);
  return out.u.allFinite() ? status_ok : status_non_finite;
}

// q̇ and v̇ (eqs. 6, 9-10) for τ = B u + τ0 − ∂V/∂q, with ws.t already evaluated at (q, v).
inline unsigned reduced_dynamics_with_terms(const System& s, const VectorXd& q, const VectorXd& v, const VectorXd& u,
                                            VectorXd& dq, VectorXd& dv, Workspace& ws) {
  const int nu = s.nu(), nr = s.nr;
  const Terms& t = ws.t;
  s.actuation(q, ws.B, ws.tau0);
  s.potential_gradient(q, ws.dV);
  ws.tau.noalias() = ws.B * u;
  ws.tau += ws.tau0 - ws.dV;
  ws.f.noalias() = t.S.transpose() * ws.tau;
  ws.f.noalias() -= t.Q * v;
  ws.ldlt_s.compute(t.H.topLeftCorner(nu, nu));
  ws.ldlt_r.compute(t.H.bottomRightCorner(nr, nr));
  if (ws.ldlt_s.info() != Eigen::Success || ws.ldlt_r.info() != Eigen::Success) return status_singular_inertia;
  dv.resize(s.nv());
  dv.head(nu) = ws.ldlt_s.solve(ws.f.head(nu));
  dv.tail(nr) = ws.ldlt_r.solve(ws.f.tail(nr));
  dq = t.dq;
  return dq.allFinite() && dv.allFinite() ? status_ok : status_non_finite;
}

// q̇ and v̇ (eqs. 6, 9-10) for τ = B u + τ0 − ∂V/∂q.
inline unsigned reduced_dynamics(const System& s, const VectorXd& q, const VectorXd& v, const VectorXd& u, VectorXd& dq,
                                 VectorXd& dv, Workspace& ws) {
  if (!evaluate_terms(s, q, v, ws)) return status_singular_inertia;
  return reduced_dynamics_with_terms(s, q, v, u, dq, dv, ws);
}

// One baseline step, the counterpart of pcdgen::control_step + one pcdgen::reduced_dynamics.
inline unsigned step(const System& s, const VectorXd& q, const VectorXd& v, const VectorXd& r_sigma, Workspace& ws,
                     Output& out, VectorXd& dq, VectorXd& dv) {
  unsigned status = control(s, q, v, r_sigma, ws, out);
  status |= reduced_dynamics(s, q, v, out.u, dq, dv, ws);
  return status;
}

// The same, evaluating the terms once for both (a lower bound on the baseline's cost: the
// generated step evaluates its terms twice, in control_step and in reduced_dynamics).
inline unsigned step_shared_terms(const System& s, const VectorXd& q, const VectorXd& v, const VectorXd& r_sigma,
                                  Workspace& ws, Output& out, VectorXd& dq, VectorXd& dv) {
  unsigned status = control(s, q, v, r_sigma, ws, out);
  status |= reduced_dynamics_with_terms(s, q, v, out.u, dq, dv, ws);
  return status;
}

// The baseline's v = [νs; ṙ] for a constrained q̇ (Ds is orthonormal at q).
inline VectorXd velocity_from_dq(const System& s, const VectorXd& q, const VectorXd& dq, Workspace& ws) {
  VectorXd v0 = VectorXd::Zero(s.nv());
  evaluate_terms(s, q, v0, ws);
  const auto rdot = dq.tail(s.nr);
  VectorXd v(s.nv());
  v.head(s.nu()) = ws.t.Ds.transpose() * (dq.head(s.ns) - ws.t.beta * rdot);
  v.tail(s.nr) = rdot;
  return v;
}

struct CheckResult {
  bool ok = false;
  double ddq_error = 0, ddq_scale = 0, ur_error = 0, ur_scale = 0, dq_error = 0;
  std::string message;
};

// At the state (q, v) of the generated Model (v in the generated Ds basis) and a given input u:
// the baseline's q̈ = S v̇ + Ṡ v against the generated pcdgen::reduced_dynamics with Ṡ from a
// fourth-order central difference of the generated S, and the basis-independent ur of eq. (25).
template <class Model>
CheckResult check_against_generated(const typename Model::Params& P, const typename Model::Gains& G,
                                    const Vec<Model::n>& q, const Vec<Model::nv>& v, const Vec<Model::nr>& r_sigma,
                                    const Vec<Model::ni>& u, double tolerance = 1e-6) {
  constexpr int n = Model::n, nv = Model::nv, nr = Model::nr;
  CheckResult r;
  // Generated.
  pcdgen::Workspace<Model> w;
  Vec<n> dq_g;
  Vec<nv> dv_g;
  if (pcdgen::reduced_dynamics<Model>(P, q, v, u, dq_g, dv_g, w) != status_ok) {
    r.message = "generated reduced_dynamics failed";
    return r;
  }
  auto S_at = [&](double tt) {
    typename Model::Kinematics k;
    Model::kinematics(P, Vec<n>(q + tt * dq_g), k);
    return k.S.dense();
  };
  const double h = 1e-3;
  const Mat<n, nv> Sdot_g = (S_at(-2 * h) - 8 * S_at(-h) + 8 * S_at(h) - S_at(2 * h)) / (12 * h);
  const Vec<n> ddq_g = S_at(0) * dv_g + Sdot_g * v;
  Vec<nr> ur_g;
  pcdgen::evaluate_terms<Model>(P, q, v, w);
  pcdgen::control_ur_pbsc<Model>(G, q, v, w, r_sigma, ur_g);
  // Baseline, same physical state.
  const System s = make_system<Model>(P, G);
  Workspace ws(s);
  const VectorXd qd = q, dqd = dq_g, ud = u, rs = r_sigma;
  const VectorXd vb = velocity_from_dq(s, qd, dqd, ws);
  VectorXd dq_b, dv_b;
  if (reduced_dynamics(s, qd, vb, ud, dq_b, dv_b, ws) != status_ok) {
    r.message = "baseline reduced_dynamics failed";
    return r;
  }
  const VectorXd ddq_b = ws.t.S * dv_b + ws.t.Sdot * vb;
  Output out;
  control(s, qd, vb, rs, ws, out);
  r.dq_error = (dq_b - dqd).norm();
  r.ddq_error = (ddq_b - VectorXd(ddq_g)).norm();
  r.ddq_scale = 1.0 + ddq_g.norm();
  r.ur_error = (out.ur - VectorXd(ur_g)).norm();
  r.ur_scale = 1.0 + ur_g.norm();
  r.ok = r.dq_error <= tolerance * (1.0 + dq_g.norm()) && r.ddq_error <= tolerance * r.ddq_scale &&
         r.ur_error <= tolerance * r.ur_scale;
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "%s: |ddq_baseline - ddq_generated| = %.3g (scale %.3g), |ur error| = %.3g (scale %.3g), |dq error| = %.3g",
      Model::name, r.ddq_error, r.ddq_scale, r.ur_error, r.ur_scale, r.dq_error);
  r.message = buf;
  return r;
}

}  // namespace pcdgen::bench::baseline
