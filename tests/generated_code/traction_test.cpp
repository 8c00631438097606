// The traction figures of the generated Model::traction() and the simulator's report
// (runtime/pcdgen/traction.hpp), against computations written here:
//   - the WMR's lateral axle force in closed form: the centre of mass, d ahead of the axle, has the
//     lateral acceleration ν ω + d ω̇, and the no-side-slip force λ is the only lateral force, so
//     λ = m (ν ω + d ω̇); each wheel needs (u/rw)² + (λ/2)²; each carries the static load of a robot
//     whose caster lies a = 0.1 m ahead of the centre of mass: moments about the axle leave the two
//     wheels m g a/(d + a), N = m g a/(2(d + a)) each;
//   - the same for every robot of the formation, with that robot's m and d;
//   - the coin's contact force as the rate of its linear momentum m (ẋ, ẏ) (no other force acts on
//     x, y), by a central difference of two RK4 steps forward and back in time;
//   - a run whose commands exceed μN is reported (count > 0, peak > 1), a gentle one is not.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "pcdgen/simulation.hpp"
#include "vertical_coin/vertical_coin.hpp"
#include "wmr/wmr.hpp"
#include "wmr_formation4/wmr_formation4.hpp"

namespace {

using pcdgen::Vec;
using Wmr = pcdgen_sys_wmr::Model;
using Coin = pcdgen_sys_vertical_coin::Model;
using Formation = pcdgen_sys_wmr_formation4::Model;

constexpr double g = 9.81;
constexpr double caster = 0.1;  // [m] ahead of the centre of mass (scripts/mjcf_wmr_team.py, systems/mjcf/wmr.xml)

double wheel_load(double m, double d) { return m * g * caster / (2 * (d + caster)); }

// A generic state and input: q_i = sin(1 + i + s), v_i = cos(2 + 3i + s), u_k = 2 sin(3 + k + s).
template <class Model>
void generic(int seed, Vec<Model::n>& q, Vec<Model::nv>& v, Vec<Model::ni>& u) {
  for (int i = 0; i < Model::n; ++i) q(i) = std::sin(1.0 + i + seed);
  for (int i = 0; i < Model::nv; ++i) v(i) = std::cos(2.0 + 3 * i + seed);
  for (int k = 0; k < Model::ni; ++k) u(k) = 2 * std::sin(3.0 + k + seed);
}

template <class Model>
Vec<Model::nv> accelerations(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                             const Vec<Model::ni>& u) {
  pcdgen::Workspace<Model> w;
  Vec<Model::n> dq;
  Vec<Model::nv> dv;
  EXPECT_EQ(pcdgen::reduced_dynamics<Model>(P, q, v, u, dq, dv, w), pcdgen::status_ok);
  return dv;
}

TEST(Traction, WmrWheelForcesAreTheClosedForm) {
  const Wmr::Params P;
  ASSERT_EQ(Wmr::contact_count, 2);
  for (int seed = 0; seed < 8; ++seed) {
    Vec<Wmr::n> q;
    Vec<Wmr::nv> v;
    Vec<Wmr::ni> u;
    generic<Wmr>(seed, q, v, u);
    const Vec<Wmr::nv> dv = accelerations<Wmr>(P, q, v, u);
    Vec<2> force2, normal;
    Wmr::traction(P, q, v, dv, u, force2, normal);
    // v = (ν, ω): the admissible velocity along the heading and the turning rate.
    const double lateral = P.p_m * (v(0) * v(1) + P.p_d * dv(1));
    for (int k = 0; k < 2; ++k) {
      const double expected = std::pow(u(k) / P.p_rw, 2) + std::pow(lateral / 2, 2);
      EXPECT_NEAR(force2(k), expected, 1e-12 * expected) << "seed " << seed << " wheel " << k;
      EXPECT_NEAR(normal(k), wheel_load(P.p_m, P.p_d), 1e-12);
    }
  }
}

TEST(Traction, FormationRobotsAreEachTheClosedForm) {
  const Formation::Params P;
  constexpr int N = 4;
  ASSERT_EQ(Formation::contact_count, 2 * N);
  Vec<Formation::n> q;
  Vec<Formation::nv> v;
  Vec<Formation::ni> u;
  generic<Formation>(5, q, v, u);
  const Vec<Formation::nv> dv = accelerations<Formation>(P, q, v, u);
  Vec<Formation::contact_count> force2, normal;
  Formation::traction(P, q, v, dv, u, force2, normal);
  for (int k = 0; k < N; ++k) {
    // v = (ν1 … νN, ω1 … ωN); robot k's inputs are u(2k) (right) and u(2k + 1) (left).
    const double m = P.p_m[k], d = P.p_d[k];
    const double lateral = m * (v(k) * v(N + k) + d * dv(N + k));
    for (int wheel = 0; wheel < 2; ++wheel) {
      const double expected = std::pow(u(2 * k + wheel) / P.p_rw, 2) + std::pow(lateral / 2, 2);
      EXPECT_NEAR(force2(2 * k + wheel), expected, 1e-12 * expected) << "robot " << k + 1;
      EXPECT_NEAR(normal(2 * k + wheel), wheel_load(m, d), 1e-12);
    }
  }
  EXPECT_STREQ(Formation::contact_names[2], "right2");
}

TEST(Traction, CoinContactForceIsTheMomentumRate) {
  const Coin::Params P;
  for (int seed = 0; seed < 4; ++seed) {
    pcdgen::State<Coin> x;
    Vec<Coin::ni> u;
    generic<Coin>(seed, x.q, x.v, u);
    const Vec<Coin::nv> dv = accelerations<Coin>(P, x.q, x.v, u);
    Vec<1> force2, normal;
    Coin::traction(P, x.q, x.v, dv, u, force2, normal);
    // m (ẋ, ẏ) at t ± h under the held input; ẋ, ẏ = (S v)_x, y from the reduced dynamics.
    const double h = 1e-4;
    auto momentum = [&](double step) {
      pcdgen::State<Coin> y = x;
      pcdgen::Workspace<Coin> w;
      EXPECT_EQ(pcdgen::rk4_step<Coin>(P, y, u, step, w), pcdgen::status_ok);
      Vec<Coin::n> dq;
      Vec<Coin::nv> unused;
      pcdgen::reduced_dynamics<Coin>(P, y.q, y.v, u, dq, unused, w);
      return Vec<2>(P.p_m * dq(0), P.p_m * dq(1));
    };
    const Vec<2> rate = (momentum(h) - momentum(-h)) / (2 * h);
    EXPECT_NEAR(std::sqrt(force2(0)), rate.norm(), 1e-6 * std::max(1.0, rate.norm())) << "seed " << seed;
    EXPECT_GT(rate.norm(), 1e-3);  // the case tests something
    EXPECT_NEAR(normal(0), P.p_m * g, 1e-12);
  }
}

// The monitor's counts and peaks over a sequence of samples, against the ratios computed here from
// Model::traction(): the same whether the monitor was prepared for P (the limits 1/(μN)² once, as
// simulate() does for normal forces of the parameters alone) or not (N at every sample), and for
// a P other than the prepared one.
TEST(Traction, MonitorReportIsTheRatiosOfEverySample) {
  ASSERT_TRUE(Formation::traction_normal_fixed);
  const Formation::Params P;
  Formation::Params other = P;  // equal values, another object: the monitor cannot know it is equal
  constexpr int nc = Formation::contact_count;
  pcdgen::TractionMonitor<Formation> prepared, unprepared, elsewhere;
  prepared.prepare(P);
  elsewhere.prepare(other);
  pcdgen::TractionSummary a, b, c;
  double peak = 0;
  int peak_sample = -1, peak_contact = -1;
  long exceeded = 0;
  std::array<long, nc> by_contact{};
  std::array<double, nc> contact_peak{};
  constexpr int samples = 40;
  for (int seed = 0; seed < samples; ++seed) {
    Vec<Formation::n> q;
    Vec<Formation::nv> v;
    Vec<Formation::ni> u;
    generic<Formation>(seed, q, v, u);
    u *= 0.02 * (seed % 7);  // from gentle to beyond μN
    const Vec<Formation::nv> dv = accelerations<Formation>(P, q, v, u);
    Vec<nc> force2, normal;
    Formation::traction(P, q, v, dv, u, force2, normal);
    bool any = false;
    for (int k = 0; k < nc; ++k) {
      const double ratio = std::sqrt(force2(k)) / (Formation::contact_mu[k] * normal(k));
      if (ratio > 1) ++by_contact[k], any = true;
      contact_peak[k] = std::max(contact_peak[k], ratio);
      if (ratio > peak) peak = ratio, peak_sample = seed, peak_contact = k;
    }
    exceeded += any ? 1 : 0;
    const double t = 0.1 * seed;
    prepared.sample(P, q, v, dv, u, t, a);
    unprepared.sample(P, q, v, dv, u, t, b);
    elsewhere.sample(P, q, v, dv, u, t, c);
  }
  ASSERT_GT(exceeded, 0);
  ASSERT_LT(exceeded, samples);
  for (auto* monitor : {&prepared, &unprepared, &elsewhere}) {
    pcdgen::TractionSummary& s = monitor == &prepared ? a : monitor == &unprepared ? b : c;
    monitor->finish(s);
    EXPECT_EQ(s.samples, samples);
    EXPECT_EQ(s.exceeded, exceeded);
    EXPECT_NEAR(s.peak_ratio, peak, 1e-12 * peak);
    EXPECT_DOUBLE_EQ(s.peak_time, 0.1 * peak_sample);
    EXPECT_EQ(s.peak_contact, peak_contact);
    for (int k = 0; k < nc; ++k) {
      EXPECT_EQ(s.contact_exceeded[k], by_contact[k]) << "contact " << k;
      EXPECT_NEAR(s.contact_peak[k], contact_peak[k], 1e-12 * contact_peak[k]) << "contact " << k;
    }
  }
}

// The WMR from (x, y, θ) = (x0, x0, 0) at rest under PBVC, the spec's gains, ideal actuators.
pcdgen::SimulationSummary wmr_run(double x0) {
  const Wmr::Params P;
  const Wmr::Gains G;
  pcdgen::State<Wmr> x;
  x.q << x0, x0, 0;
  x.v.setZero();
  pcdgen::SimulationSettings s;
  s.t_final = 10;
  s.dt = 1e-3;
  std::FILE* f = std::tmpfile();
  const pcdgen::CsvLogger<Wmr> log(f);
  const pcdgen::SimulationSummary out = pcdgen::simulate<Wmr>(P, G, x, s, log);
  std::fclose(f);
  return out;
}

TEST(Traction, RunBeyondTractionIsReportedAndGentleOneIsNot) {
  const pcdgen::SimulationSummary hard = wmr_run(1.0);
  ASSERT_TRUE(hard.traction.present);
  EXPECT_EQ(hard.traction.samples, hard.samples);
  EXPECT_GT(hard.traction.exceeded, 0);
  EXPECT_GT(hard.traction.peak_ratio, 1.0);
  EXPECT_GE(hard.traction.peak_time, 0.0);
  EXPECT_NEAR(hard.traction.fraction, static_cast<double>(hard.traction.exceeded) / hard.traction.samples, 1e-15);
  ASSERT_EQ(hard.traction.contact_peak.size(), 2u);
  EXPECT_DOUBLE_EQ(std::max(hard.traction.contact_peak[0], hard.traction.contact_peak[1]), hard.traction.peak_ratio);
  const pcdgen::SimulationSummary gentle = wmr_run(0.01);
  ASSERT_TRUE(gentle.traction.present);
  EXPECT_EQ(gentle.traction.exceeded, 0);
  EXPECT_GT(gentle.traction.peak_ratio, 0.0);
  EXPECT_LT(gentle.traction.peak_ratio, 1.0);
}

}  // namespace
