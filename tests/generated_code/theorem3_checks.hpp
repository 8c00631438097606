#pragma once
// Independent checks of the paper scenarios: Theorem 3's switching conditions
// and the actuators' clamp recomputed from a run's logged samples, with the geometry written here
// in closed form from the spec files (systems/*.yaml) and the paper, never taken from the
// supervisor, its switch events or the generated Model.
//
// For every system below ϕs is quadratic, ϕs = ½ (s − s*)ᵀ K (s − s*) (the coin's and the hopping
// robot's by their `potential:` expression, the formations' by eq. (36), K = ks L ⊗ I₂, s* the
// offsets). The switching manifold of eq. (26), G_σ = {s : Ds(r_σ)ᵀ ∇ϕs(s) = 0}, is then the
// affine subspace {s : (K Ds(r_σ))ᵀ (s − s*) = 0} through s*, and the Euclidean distance of s from
// it is the length of the orthogonal projection of s − s* on range(K Ds(r_σ)), computed here by an
// SVD. Ds(r) is any basis of the s-velocities the constraints allow (ṡ ∈ range Ds(r)); the
// manifold does not depend on which.
//
// Lemma 2's εv, restated for a basis with DsᵀDs ≠ I (νs in the generated basis, where the spec's
// bs acts): κs = ½ νsᵀHsνs ≤ ½ λ̄ ‖ṡ‖² with λ̄ the largest generalized eigenvalue of (Hs, DsᵀDs),
// and νsᵀbsνs ≥ σ(bs)/c̄ ‖ṡ‖² with c̄ the largest eigenvalue of DsᵀDs, both over the shapes r
// passes through; with the paper's ∫‖ṡ‖² ≥ ‖ṡ(ti)‖ D' over a travel of D' = D − 2δm, the
// dissipation absorbs κs(ti) when ‖ṡ(ti)‖ < εv* = 2 σ(bs) D' / (c̄ λ̄). Each system below has λ̄ and
// c̄ in closed form from its kinetic energy and constraints (lemma2_eps_v).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace theorem3 {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double pi = std::numbers::pi;

// One logged control sample, as simulate() hands it to its logger: the plant's q, q̇ and v at
// the sample time, σ (the supervisor's index + 1; 0 after the final switch to r_d), the laws'
// output (us, ur), the commanded and the applied inputs, and each input's joint velocity.
struct Sample {
  double t = 0;
  VectorXd q, dq, v, us, ur, u_cmd, u, omega;
  int sigma = 0;
};

// A logger for simulate() (any class with header() and row(), both const) that keeps the rows.
template <class Model>
class Recorder {
 public:
  explicit Recorder(std::vector<Sample>* out) : out_(out) {}
  void header() const {}
  template <class Row>
  void row(const Row& r) const {
    Sample s;
    s.t = r.t;
    s.q = r.q;
    s.dq = r.dq;
    s.v = r.v;
    s.us = r.c.us;
    s.ur = r.c.ur;
    s.u_cmd = r.u_cmd;
    s.u = r.c.u;
    s.omega = r.omega;
    s.sigma = r.sigma;
    out_->push_back(std::move(s));
  }

 private:
  std::vector<Sample>* out_;
};

// Euclidean distance of s from {x : Aᵀ(x − s*) = 0}: ‖projection of s − s* on range A‖.
inline double affine_distance(const MatrixXd& A, const VectorXd& s, const VectorXd& s_star) {
  const Eigen::JacobiSVD<MatrixXd> svd(A, Eigen::ComputeThinU);
  const VectorXd& sv = svd.singularValues();
  const double tol = 1e-10 * std::max(1.0, sv.size() > 0 ? sv(0) : 0.0);
  const VectorXd e = s - s_star;
  double d2 = 0;
  for (int k = 0; k < sv.size(); ++k)
    if (sv(k) > tol) d2 += std::pow(svd.matrixU().col(k).dot(e), 2);
  return std::sqrt(d2);
}

// The Laplacian of the ring graph on N nodes (edges (k, k+1) and (N, 1)), Kronecker I₂.
inline MatrixXd ring_laplacian_2d(int N) {
  MatrixXd L = MatrixXd::Zero(2 * N, 2 * N);
  for (int a = 0; a < N; ++a) {
    const int b = (a + 1) % N;
    for (int c = 0; c < 2; ++c) {
      L(2 * a + c, 2 * a + c) += 1;
      L(2 * b + c, 2 * b + c) += 1;
      L(2 * a + c, 2 * b + c) -= 1;
      L(2 * b + c, 2 * a + c) -= 1;
    }
  }
  return L;
}

// One input's actuator from the spec's actuation.actuators (docs/spec-format.md): |u| ≤ L; a
// geared DC motor with peak joint torque P = G·τs whose driving torque falls linearly to 0 at the
// motor's no-load speed (F = max(0, P(1 − G|ω|/ω0)) in the direction of motion, P against it).
struct ActuatorSpec {
  double limit = INFINITY, gear = 1, stall = INFINITY, no_load = INFINITY;
  // [lo, hi] at joint velocity ω, also capped by `extra` (the emulated experiment's u_max).
  std::array<double, 2> range(double omega, double extra) const {
    const double P = gear * stall;
    const double F = std::isfinite(no_load) ? std::max(0.0, P * (1 - gear * std::abs(omega) / no_load)) : P;
    const double L = std::min(limit, extra);
    const double hi = std::min(L, omega > 0 ? F : P), lo = -std::min(L, omega < 0 ? F : P);
    return {lo, hi};
  }
};

// ---- The systems, from systems/*.yaml --------------------------------------------------------

// systems/vertical_coin.yaml: s = (x, y, φ), r = θ; ẋ = ρ cos θ φ̇, ẏ = ρ sin θ φ̇, so
// ṡ = (ρ cos θ, ρ sin θ, 1) φ̇; ϕs = ks/2 (x² + y² + φ²); θσ design's D-optimal set; PBSC r_d = π/3.
// The PBSC's tuned settings (control.pbsc.gains: ks, bs, kp, kd; its stop level).
struct CoinSpec {
  static constexpr int ns = 3, nr = 1;
  static constexpr double ks = 41.1464069, rho = 1, delta_o = 0.0822928138, bs = 19.73881644, kp = 6.931212442,
                          kd = 0.7573775169, m = 2, J = 1.5;
  static constexpr std::array<double, 3> theta_sigma = {-1.121689944, 0.9727051589, 3.067100261};
  static constexpr double r_d = pi / 3;
  static double phi(const VectorXd& q) { return ks / 2 * (q(0) * q(0) + q(1) * q(1) + q(2) * q(2)); }
  static MatrixXd K() { return ks * MatrixXd::Identity(3, 3); }
  static VectorXd s_star() { return VectorXd::Zero(3); }
  static MatrixXd Ds(const VectorXd& r) {
    MatrixXd D(3, 1);
    D << rho * std::cos(r(0)), rho * std::sin(r(0)), 1;
    return D;
  }
  static VectorXd r_sigma(int sigma) { return VectorXd::Constant(1, theta_sigma[static_cast<std::size_t>(sigma)]); }
  static std::vector<ActuatorSpec> actuators() { return {{.limit = 20}, {.limit = 20}}; }
  // With νs = φ̇: Hs = mρ² + J, DsᵀDs = ρ² + 1 for every θ, so λ̄ c̄ = mρ² + J.
  static double lemma2_eps_v(double travel) { return 2 * bs * travel / (m * rho * rho + J); }
  // (Bᵀq̇): u_roll acts on φ, u_steer on θ.
  static VectorXd omega(const VectorXd& /*q*/, const VectorXd& dq) { return VectorXd{{dq(2), dq(3)}}; }
};

// systems/hopping_robot.yaml: s = (θb, θl), r = l; Ib θ̇b + ml l² θ̇l = 0, so ṡ ∈ span (ml l², −Ib);
// ϕs = 47/2 (0.15 (θb − π/4)² + (θl − 3π/4)²); lσ ∈ {d, (1 + α)d} with d = 0.5, α = 2.
struct HoppingSpec {
  static constexpr int ns = 2, nr = 1;
  static constexpr double Ib = 0.5, ml = 1.0, d = 0.5, alpha = 2.0, delta_o = 0.03, bs = 8.479578031;  // PBSC's, tuned
  static double phi(const VectorXd& q) {
    return 47.0 / 2 * (0.15 * std::pow(q(0) - pi / 4, 2) + std::pow(q(1) - 3 * pi / 4, 2));
  }
  static MatrixXd K() { return 47.0 * Eigen::Vector2d(0.15, 1.0).asDiagonal(); }
  static VectorXd s_star() { return VectorXd{{pi / 4, 3 * pi / 4}}; }
  static MatrixXd Ds(const VectorXd& r) {
    MatrixXd D(2, 1);
    D << ml * r(0) * r(0), -Ib;
    return D;
  }
  static VectorXd r_sigma(int sigma) { return VectorXd::Constant(1, sigma == 0 ? d : (1 + alpha) * d); }
  static std::vector<ActuatorSpec> actuators() { return {{.limit = 20}, {.limit = 50}}; }
  // With x = ml l² over the leg's range l ∈ [d, (1 + α)d]: Hs = Dsᵀ diag(Ib, ml l²) Ds =
  // Ib x (x + Ib), DsᵀDs = x² + Ib², so c̄ = x_max² + Ib² and λ̄ = max f(x), f = Ib x (x + Ib)/(x² + Ib²),
  // whose one stationary point is x = (1 + √2) Ib.
  static double lemma2_eps_v(double travel) {
    const double x_lo = ml * d * d, x_hi = ml * std::pow((1 + alpha) * d, 2), x_star = (1 + std::sqrt(2.0)) * Ib;
    const auto f = [](double x) { return Ib * x * (x + Ib) / (x * x + Ib * Ib); };
    double lambda = std::max(f(x_lo), f(x_hi));
    if (x_star > x_lo && x_star < x_hi) lambda = std::max(lambda, f(x_star));
    return 2 * bs * travel / ((x_hi * x_hi + Ib * Ib) * lambda);
  }
  // τ = (τw, −τw, f_l): ω_τw = θ̇b − θ̇l, ω_fl = l̇.
  static VectorXd omega(const VectorXd& /*q*/, const VectorXd& dq) { return VectorXd{{dq(0) - dq(1), dq(2)}}; }
};

// Formations of differential-drive robots (wmr_formation4.yaml, wmr_experiment3.yaml):
// s = (x1, y1, …, xN, yN), r = (θ1, …, θN); sin θk ẋk − cos θk ẏk = 0, so ṡ ∈ span of the
// columns e_k ⊗ (cos θk, sin θk); ϕs of eq. (36) over the ring graph; θσ the same for every robot.
// τ of input u_right_k: (cos θk, sin θk, c_k)/rw on (xk, yk, θk); u_left_k: (cos θk, sin θk, −c_k)/rw.
template <int N>
struct FormationSpec {
  static constexpr int ns = 2 * N, nr = N;
  double ks = 0, delta_o = 0, bs = 0, rw = 0.0325;
  std::array<std::array<double, 2>, N> offsets{};
  std::array<double, N> c{}, mass{};
  std::array<double, 2> theta_sigma = {pi / 4, 3 * pi / 4};
  std::vector<ActuatorSpec> wheels;  // u_right1, u_left1, u_right2, …
  VectorXd s_star() const {
    VectorXd o(2 * N);
    for (int k = 0; k < N; ++k) o(2 * k) = offsets[k][0], o(2 * k + 1) = offsets[k][1];
    return o;
  }
  MatrixXd K() const { return ks * ring_laplacian_2d(N); }
  double phi(const VectorXd& q) const {
    const VectorXd e = q.head(2 * N) - s_star();
    double p = 0;
    for (int a = 0; a < N; ++a) {
      const int b = (a + 1) % N;
      if (N == 2 && a == 1) break;  // a single edge for two robots
      p += ks / 2 * ((e.segment<2>(2 * a) - e.segment<2>(2 * b)).squaredNorm());
    }
    return p;
  }
  static MatrixXd Ds(const VectorXd& r) {
    MatrixXd D = MatrixXd::Zero(2 * N, N);
    for (int k = 0; k < N; ++k) D(2 * k, k) = std::cos(r(k)), D(2 * k + 1, k) = std::sin(r(k));
    return D;
  }
  VectorXd r_sigma(int sigma) const { return VectorXd::Constant(N, theta_sigma[static_cast<std::size_t>(sigma)]); }
  std::vector<ActuatorSpec> actuators() const { return wheels; }
  // νs = the robots' forward speeds (unit columns): DsᵀDs = I, and along the constraint the
  // kinetic energy's m d θ̇ (cos θ ẏ − sin θ ẋ) term vanishes, so Hs = diag(m_k): λ̄ c̄ = max m_k.
  double lemma2_eps_v(double travel) const { return 2 * bs * travel / *std::max_element(mass.begin(), mass.end()); }
  VectorXd omega(const VectorXd& q, const VectorXd& dq) const {
    VectorXd w(2 * N);
    for (int k = 0; k < N; ++k) {
      const double th = q(2 * N + k), along = std::cos(th) * dq(2 * k) + std::sin(th) * dq(2 * k + 1);
      w(2 * k) = (along + c[k] * dq(2 * N + k)) / rw;
      w(2 * k + 1) = (along - c[k] * dq(2 * N + k)) / rw;
    }
    return w;
  }
};

// systems/wmr_formation4.yaml with its PBSC gains: ks = 1.952344508, bs = 3.520847219,
// ϕs ≤ 1.952344508e-4 (the paper's ks = 200, ϕs ≤ 0.02 scaled to its ks), design's switching set
// θ ≈ {0.6366, 2.2074} for every robot, a unit square, masses 1, 2, 0.5, 1.1;
// every wheel a Pololu 37D motor (τs = 0.049 N m, ω0 = 1047 rad/s) through 18.75:1; c = 0.1 m for
// every robot.
inline FormationSpec<4> formation4_spec() {
  FormationSpec<4> f;
  f.ks = 1.952344508, f.delta_o = 1.952344508e-4, f.bs = 3.520847219;
  f.theta_sigma = {0.6366003525, 2.207396679};
  f.offsets = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  f.c = {0.1, 0.1, 0.1, 0.1};
  f.mass = {1, 2, 0.5, 1.1};
  f.wheels.assign(8, ActuatorSpec{.gear = 18.75, .stall = 0.049, .no_load = 1047});
  return f;
}

// systems/wmr_experiment3.yaml with its PBSC gains: ks = 96.69503721, bs = 114.9122982,
// ϕs ≤ 0.01289267163 (the paper's ks = 75, ϕs ≤ 0.01 scaled to its ks), the upside-down
// triangle, masses 4.74, 3.48, 3.48;
// robot 1 (the large one, c = 0.135 m) through 51:1, robots 2 and 3 (c = 0.1 m) through 18:1.
inline FormationSpec<3> experiment3_spec() {
  FormationSpec<3> f;
  f.ks = 96.69503721, f.delta_o = 0.01289267163, f.bs = 114.9122982;
  f.offsets = {{{0, -0.4}, {-0.3, 0.2}, {0.3, 0.2}}};
  f.c = {0.135, 0.1, 0.1};
  f.mass = {4.74, 3.48, 3.48};
  f.wheels.assign(6, ActuatorSpec{.gear = 18, .stall = 0.049, .no_load = 1047});
  f.wheels[0].gear = f.wheels[1].gear = 51;
  return f;
}

// ---- Theorem 3 at the logged switches -----------------------------------------------------------

struct Thresholds {
  double delta_m = 0, eps_v = 0, separation = 0;  // δm, εv, D − 2δm
};

// Sensor error allowances of the emulated experiment (0 for the ideal plant), see expect_switches.
struct Allowance {
  double distance = 0, speed = 0;
};

// The worst margins over the regular switches, for the report.
struct Margins {
  int regular = 0, final_switches = 0;
  double max_distance_ratio = 0;            // max dist(s, G_σ)/δm
  double max_speed_ratio = 0;               // max ‖ṡ‖/εv (the plant's q̇ as logged)
  double max_speed = 0;                     // max ‖ṡ‖
  double max_fd_speed_ratio = 0;            // the same with ṡ by central differences of the logged s
  double min_phi_ratio = INFINITY;          // min ϕs/δo
  double min_separation_margin = INFINITY;  // min (dist(s, G_σ') − δm) − (D − 2δm)
  double min_travel_ratio = INFINITY;       // min ‖s(t_{i+1}) − s(t_i)‖ / (D − 2δm)
  std::vector<double> phi;                  // ϕs at the regular switches
};

// The switches are where the logged σ changes: from σ(i) = sigma_{k−1} − 1 to σ(i+1) = sigma_k − 1
// (−1: the final switch to r_d). The supervisor decides at the sample's own state (simulate()
// logs x.q, x.v and q̇ = S v of the state the controller was updated with), so for the ideal plant
// every recomputed value is the one the rule had to satisfy, with no sampling error; the only
// tolerance is rounding (1e-9 relative), since the supervisor's distance comes from an iterative
// least-squares solve and ours from an SVD. The allowance covers what the supervisor could not
// see: in the emulated experiment it judged measured poses and filtered velocities.
template <class Spec>
Margins expect_switches(const Spec& spec, const std::vector<Sample>& log, const Thresholds& b,
                        const Allowance& allow = {}) {
  constexpr int ns = Spec::ns;
  constexpr double rounding = 1e-9;
  Margins m;
  const MatrixXd K = spec.K();
  const VectorXd s_star = spec.s_star();
  const auto dist = [&](const VectorXd& q, int sigma) {
    return affine_distance(K * spec.Ds(spec.r_sigma(sigma)), q.head(ns), s_star);
  };
  std::vector<std::size_t> regular;
  bool finished = false;
  for (std::size_t k = 1; k < log.size(); ++k) {
    if (log[k].sigma == log[k - 1].sigma) continue;
    const Sample& x = log[k];
    const int from = log[k - 1].sigma - 1, to = x.sigma - 1;
    const double phi = spec.phi(x.q);
    EXPECT_FALSE(finished) << "a switch after the final one, at t = " << x.t;
    EXPECT_GE(from, 0) << "t = " << x.t;
    if (to < 0) {  // the final switch to r_d: only inside L_δo
      ++m.final_switches;
      finished = true;
      EXPECT_LE(phi, spec.delta_o * (1 + rounding)) << "final switch outside L_δo at t = " << x.t;
      continue;
    }
    ++m.regular;
    regular.push_back(k);
    m.phi.push_back(phi);
    // 1) s ∉ L_δo, with ϕs as written in the spec.
    EXPECT_GT(phi, spec.delta_o) << "switch inside L_δo at t = " << x.t;
    m.min_phi_ratio = std::min(m.min_phi_ratio, phi / spec.delta_o);
    // 2) dist(s, G_σ(i)) ≤ δm.
    const double d_from = dist(x.q, from);
    EXPECT_LE(d_from, b.delta_m * (1 + rounding) + allow.distance)
        << "t = " << x.t << ": s is " << d_from << " from G_" << from << ", δm = " << b.delta_m;
    m.max_distance_ratio = std::max(m.max_distance_ratio, d_from / b.delta_m);
    // 3) ‖ṡ‖ ≤ εv: the plant's ṡ as logged, and ṡ by central differences of the logged s, whose
    // error for a C¹ trajectory (s̈ jumps at samples under the zero-order hold) is at most h·a/2
    // for ‖s̈‖ ≤ a over [t − h, t + h]. a is taken as twice the largest second difference of the
    // intervals before and after t, each on its own side: at a switch s̈ can reverse at t, where
    // the centred second difference cancels.
    const double speed = x.dq.head(ns).norm();
    EXPECT_LE(speed, b.eps_v * (1 + rounding) + allow.speed) << "t = " << x.t << ": ‖ṡ‖ = " << speed;
    m.max_speed_ratio = std::max(m.max_speed_ratio, speed / b.eps_v);
    m.max_speed = std::max(m.max_speed, speed);
    if (k + 1 < log.size()) {
      const double h = log[k + 1].t - x.t;
      const VectorXd sp = log[k + 1].q.head(ns), s0 = x.q.head(ns), sm = log[k - 1].q.head(ns);
      double second = (sp - 2 * s0 + sm).norm();
      if (k >= 2) second = std::max(second, (s0 - 2 * sm + log[k - 2].q.head(ns)).norm());
      if (k + 2 < log.size()) second = std::max(second, (log[k + 2].q.head(ns) - 2 * sp + s0).norm());
      const double fd = (sp - sm).norm() / (2 * h), a = 2 * second / (h * h);
      EXPECT_NEAR(fd, speed, h * a / 2 + 1e-9) << "logged q̇ against the logged s at t = " << x.t;
      EXPECT_LE(fd, b.eps_v + h * a / 2 + allow.speed) << "t = " << x.t << ": ‖ṡ‖ by differences = " << fd;
      m.max_fd_speed_ratio = std::max(m.max_fd_speed_ratio, fd / b.eps_v);
    }
    // (28): the new manifold's strip at least D − 2δm away: dist(s, G_σ') − δm ≥ D − 2δm.
    const double d_to = dist(x.q, to);
    EXPECT_GE(d_to - b.delta_m, b.separation * (1 - rounding) - allow.distance)
        << "t = " << x.t << ": G_" << to << " is " << d_to << " away";
    m.min_separation_margin = std::min(m.min_separation_margin, d_to - b.delta_m - b.separation);
  }
  // ϕs strictly decreasing over the regular switches (Theorem 3's proof, from (27) and Lemma 2),
  // and Lemma 2's premise: s travels at least D − 2δm between two of them (s(t_i) is at least
  // D − δm from G_σ(i+1), s(t_{i+1}) within δm of it).
  for (std::size_t i = 1; i < regular.size(); ++i) {
    EXPECT_LT(m.phi[i], m.phi[i - 1]) << "switch " << i << " at t = " << log[regular[i]].t;
    const double travel = (log[regular[i]].q.head(ns) - log[regular[i - 1]].q.head(ns)).norm();
    EXPECT_GE(travel, b.separation - 2 * allow.distance) << "switch " << i << " at t = " << log[regular[i]].t;
    m.min_travel_ratio = std::min(m.min_travel_ratio, travel / b.separation);
  }
  EXPECT_GE(m.regular, 2);
  EXPECT_EQ(m.final_switches, 1);
  return m;
}

// ---- The actuators at every logged sample ------------------------------------------------------

struct Saturation {
  std::vector<int> limited;  // per input: samples where the command lay outside the torque range
  int samples = 0;
  double worst_fraction() const {
    int w = 0;
    for (int l : limited) w = std::max(w, l);
    return samples > 0 ? static_cast<double>(w) / samples : 0;
  }
};

// What the clamp alone does not guarantee: where the command lies inside the spec's torque range at
// the sample's joint velocity, the applied input is the command (the actuator did not saturate);
// where it lies outside, the applied input is the nearer end of the range. ω is the logged Bᵀq̇;
// `check_omega`: also recompute it from the logged q, q̇ with the nominal B (the ideal plant's).
template <class Spec>
Saturation expect_actuators(const Spec& spec, const std::vector<Sample>& log, double extra_limit, bool check_omega,
                            const std::vector<std::string>& names) {
  const std::vector<ActuatorSpec> act = spec.actuators();
  Saturation sat;
  sat.limited.assign(act.size(), 0);
  int failures = 0;
  for (const Sample& x : log) {
    ++sat.samples;
    if (check_omega) {
      const VectorXd w = spec.omega(x.q, x.dq);
      if (!((w - x.omega).norm() <= 1e-9 * std::max(1.0, w.norm())) && failures++ < 5)
        ADD_FAILURE() << "t = " << x.t << ": logged Bᵀq̇ " << x.omega.transpose() << ", ours " << w.transpose();
    }
    for (std::size_t i = 0; i < act.size(); ++i) {
      const int j = static_cast<int>(i);
      const auto [lo, hi] = act[i].range(x.omega(j), extra_limit);
      const double cmd = x.u_cmd(j), u = x.u(j), scale = 1e-12 * std::max(1.0, std::abs(cmd));
      const bool inside = cmd >= lo && cmd <= hi;
      sat.limited[i] += inside ? 0 : 1;
      const double expected = inside ? cmd : (cmd > hi ? hi : lo);
      if (!(std::abs(u - expected) <= scale) && failures++ < 5)
        ADD_FAILURE() << names[i] << " at t = " << x.t << ": commanded " << cmd << ", applied " << u << ", range ["
                      << lo << ", " << hi << "] at ω = " << x.omega(j);
    }
  }
  EXPECT_EQ(failures, 0);
  return sat;
}

}  // namespace theorem3
