// The PBSC's obstacle rule (runtime/pcdgen/supervisors.hpp, docs/obstacles.md): a member σ' of
// W(s, σ) whose straight path from s along Ds(r_σ') to the Newton point of ϕs on that slice is
// not clear of the obstacles is passed over; with none clear the farthest is taken all the same.
// Here: the exact segment clearance (pcdgen/clearance.hpp) against dense sampling of the point
// clearance, and a constructed state of the coin with two posts where the farthest manifold's
// path runs through the larger post: the supervisor takes the other one, and takes the farthest
// when the rule's table leaves that post out. The corrections, the paths, their distances to the
// posts and the order of W are computed here, from the emitted ϕs alone (central differences)
// and the coin's Ds(θ) ∝ (cos θ, sin θ, 1/ρ) in closed form.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <pcdgen/clearance.hpp>
#include <pcdgen/supervisors.hpp>

#include "vertical_coin/vertical_coin.hpp"
#include "vertical_coin_obstacles/vertical_coin_obstacles.hpp"

namespace {

using Posts = pcdgen_sys_vertical_coin_obstacles::Model;

static_assert(pcdgen::has_obstacles<Posts>());
static_assert(!pcdgen::has_obstacles<pcdgen_sys_vertical_coin::Model>());

// The least of least_clearance over `steps` + 1 evenly spaced points of the path s0 → s1: an
// upper bound of the exact least, within the path's length / steps of it for a 1-Lipschitz
// clearance.
double sampled_path_clearance(const pcdgen::ClearanceGeometry& g, const double* s0, const double* s1, int dim,
                              int steps) {
  double least = std::numeric_limits<double>::infinity();
  std::array<double, 8> s{};
  for (int k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    for (int i = 0; i < dim; ++i) s[i] = s0[i] + t * (s1[i] - s0[i]);
    least = std::min(least, pcdgen::least_clearance(g, s.data()));
  }
  return least;
}

constexpr std::array<double, 2> kPentagon[] = {{0, 0}, {1.2, -0.1}, {1.5, 0.8}, {0.6, 1.4}, {-0.3, 0.7}};
constexpr std::array<int, 2> kTwoRobots[] = {{0, 1}, {2, 3}};

TEST(SwitchRule, SegmentClearanceIsTheLeastOverThePath) {
  const pcdgen::ClearanceDisc disc{2.5, -1, 0.4};
  const pcdgen::ClearancePolygon pentagon{kPentagon, 5};
  const pcdgen::ClearanceGeometry g{kTwoRobots, 2, &disc, 1, &pentagon, 1, 0.1, 0.3};
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-2, 4);
  const int steps = 4000;
  int entering = 0, clear = 0;
  for (int trial = 0; trial < 200; ++trial) {
    double s0[4], s1[4];
    for (int i = 0; i < 4; ++i) s0[i] = coordinate(random), s1[i] = coordinate(random);
    const double exact = pcdgen::segment_clearance(g, s0, s1);
    const double sampled = sampled_path_clearance(g, s0, s1, 4, steps);
    double length = 0;
    for (int i = 0; i < 4; ++i) length += (s1[i] - s0[i]) * (s1[i] - s0[i]);
    // Each clearance is 1-Lipschitz in a robot's position, a pair's in 2× it.
    EXPECT_LE(exact, sampled + 1e-12) << trial;
    EXPECT_GE(exact, sampled - 2 * std::sqrt(length) / steps - 1e-12) << trial;
    (exact > 0 ? clear : entering) += 1;
  }
  EXPECT_GT(entering, 20);  // both kinds of path were drawn
  EXPECT_GT(clear, 20);
}

TEST(SwitchRule, SegmentThroughAPolygonIsItsDeepestPoint) {
  constexpr std::array<int, 2> one[] = {{0, 1}};
  constexpr std::array<double, 2> square[] = {{0, 0}, {0, 2}, {2, 2}, {2, 0}};  // clockwise
  const pcdgen::ClearancePolygon p{square, 4};
  const pcdgen::ClearanceGeometry g{one, 1, nullptr, 0, &p, 1, 0.25, 0};
  // Straight across the middle: the deepest point is the centre, 1 m from every edge.
  const double a[] = {-1, 1}, b[] = {3, 1};
  EXPECT_NEAR(pcdgen::segment_clearance(g, a, b), -1 - 0.25, 1e-15);
  // Past a corner: the least distance is from the corner (2, 2) to the line x + y = 5.
  const double c[] = {5, 0}, d[] = {0, 5};
  EXPECT_NEAR(pcdgen::segment_clearance(g, c, d), 1 / std::sqrt(2.0) - 0.25, 1e-15);
  // An end that is not finite is never clear.
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), 0};
  EXPECT_TRUE(std::isnan(pcdgen::segment_clearance(g, a, bad)));
}

// ∇ϕs and ∇²ϕs of the emitted ϕs by central differences (independent of the emitted derivatives).
struct Differences {
  Eigen::Vector3d grad;
  Eigen::Matrix3d hess;
};

Eigen::Vector3d gradient(const Posts::Params& P, const Posts::Gains& G, const pcdgen::Vec<Posts::n>& q, double h) {
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    pcdgen::Vec<Posts::n> a = q, b = q;
    a(i) += h, b(i) -= h;
    g(i) = (Posts::phi_s(P, G, a) - Posts::phi_s(P, G, b)) / (2 * h);
  }
  return g;
}

Differences differences(const Posts::Params& P, const Posts::Gains& G, const pcdgen::Vec<Posts::n>& q) {
  Differences d;
  d.grad = gradient(P, G, q, 1e-6);
  const double h = 1e-4;
  for (int j = 0; j < 3; ++j) {
    pcdgen::Vec<Posts::n> a = q, b = q;
    a(j) += h, b(j) -= h;
    d.hess.col(j) = (gradient(P, G, a, 1e-6) - gradient(P, G, b, 1e-6)) / (2 * h);
  }
  d.hess = 0.5 * (d.hess + d.hess.transpose()).eval();
  return d;
}

// The coin's Ds(θ) up to a scale (ẋ = ρ cos θ φ̇, ẏ = ρ sin θ φ̇): J⁺g does not depend on it.
Eigen::Vector3d coin_ds(double theta, double rho) { return {rho * std::cos(theta), rho * std::sin(theta), 1.0}; }

// The minimum-norm correction x toward G_σ for a one-column Ds: J = dᵀ∇²ϕs, g = dᵀ∇ϕs,
// x = Jᵀ g / (J Jᵀ).
Eigen::Vector3d correction(const Differences& d, const Eigen::Vector3d& ds) {
  const Eigen::RowVector3d J = ds.transpose() * d.hess;
  return J.transpose() * (ds.dot(d.grad) / J.squaredNorm());
}

// The Newton step of ϕs along the line s + τ d (d = Ds(θσ)): (dᵀ∇ϕs)/(dᵀ∇²ϕs d) d; s minus it is
// where the locked heading θσ takes the coin, to second order.
Eigen::Vector3d slice(const Differences& d, const Eigen::Vector3d& ds) {
  return ds * (ds.dot(d.grad) / ds.dot(d.hess * ds));
}

// The distance from (cx, cy) to the segment p → p + e, by projection.
double point_segment(double cx, double cy, const Eigen::Vector2d& p, const Eigen::Vector2d& e) {
  const double t = std::clamp((Eigen::Vector2d(cx, cy) - p).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (p + t * e - Eigen::Vector2d(cx, cy)).norm();
}

// The coin with posts, the rule's table without the larger post (ϕs still has its barrier).
struct PostsRuleWithoutPost1 : Posts {
  static constexpr pcdgen::ClearanceDisc smaller_post[] = {{0.55, -0.25, 0.1}};
  static constexpr pcdgen::ClearanceGeometry obstacles{
      Posts::obstacle_position, 1, smaller_post, 1, nullptr, 0, 0.3, 0};
};

TEST(SwitchRule, TheFarthestManifoldThroughAPostIsNotTaken) {
  const Posts::Params P;
  const Posts::Gains G;
  // The spec's posts (systems/vertical_coin_obstacles.yaml), read back from the emitted table.
  ASSERT_EQ(Posts::obstacles.disc_count, 2);
  ASSERT_DOUBLE_EQ(Posts::obstacles.discs[0].x, 1.35);
  ASSERT_DOUBLE_EQ(Posts::obstacles.discs[0].y, -0.85);
  ASSERT_DOUBLE_EQ(Posts::obstacles.discs[0].radius, 0.2);
  ASSERT_DOUBLE_EQ(Posts::obstacles.robot_radius, 0.3);
  const double rho = P.p_rho, pi = std::numbers::pi;
  // σ = 1 (θ = π/2), at rest with θ settled; φ chosen so that s lies on G_1: Ds(π/2)ᵀ∇ϕs = 0.
  pcdgen::Vec<Posts::n> q;
  q << 3.2, -0.85, 0.0, pi / 2;
  const auto on_g1 = [&](double phi) {
    pcdgen::Vec<Posts::n> a = q;
    a(2) = phi;
    return coin_ds(pi / 2, rho).dot(gradient(P, G, a, 1e-6));
  };
  double lo = -3, hi = 3;
  ASSERT_LT(on_g1(lo) * on_g1(hi), 0);
  for (int k = 0; k < 200; ++k) ((on_g1(lo) < 0) == (on_g1(0.5 * (lo + hi)) < 0) ? lo : hi) = 0.5 * (lo + hi);
  q(2) = 0.5 * (lo + hi);

  // The other manifolds, θ = 0 and θ = π: their corrections, foot points and paths' clearance.
  const Differences d = differences(P, G, q);
  const Eigen::Vector3d x0 = correction(d, coin_ds(0, rho)), x2 = correction(d, coin_ds(pi, rho));
  const Eigen::Vector3d a0 = slice(d, coin_ds(0, rho)), a2 = slice(d, coin_ds(pi, rho));
  const Eigen::Vector2d p(q(0), q(1));
  const auto post_clearance = [&](const Eigen::Vector3d& step, int post) {
    const pcdgen::ClearanceDisc& c = Posts::obstacles.discs[post];
    return point_segment(c.x, c.y, p, -step.head<2>()) - c.radius - Posts::obstacles.robot_radius;
  };
  const pcdgen::SwitchingThresholds& b = G.pbsc_thresholds;
  // Both are in W(s, 1), and θ = 0 is the farther: without the rule it is the one taken.
  ASSERT_GE(x0.norm() - b.delta_m, b.separation);
  ASSERT_GE(x2.norm() - b.delta_m, b.separation);
  ASSERT_GT(x0.norm(), x2.norm() + 0.5);
  // θ = 0's path crosses the larger post; θ = π's stops short of it and misses the smaller one.
  ASSERT_LT(post_clearance(a0, 0), -0.3);
  ASSERT_GT(post_clearance(a2, 0), 0.05);
  ASSERT_GT(post_clearance(a2, 1), 0.05);
  ASSERT_GT(post_clearance(a0, 1), 0.05);  // the smaller post is off this row

  pcdgen::Measures m;
  m.phi_s = Posts::phi_s(P, G, q);
  ASSERT_GT(m.phi_s, G.pbsc_stop.phi);
  const pcdgen::Vec<Posts::nv> v = pcdgen::Vec<Posts::nv>::Zero();
  const pcdgen::Vec<Posts::nr> r_d(pi / 3);

  pcdgen::PbscSupervisor<Posts> with_posts;
  with_posts.settings = b;
  with_posts.sigma = 1;
  with_posts.r_ref = pcdgen::Vec<Posts::nr>(pi / 2);
  with_posts.update(P, G, 0.0, q, v, m, r_d);
  ASSERT_EQ(with_posts.switches.count, 1);
  const pcdgen::SwitchEvent& e = with_posts.switches.events[0];
  EXPECT_LE(e.distance, b.delta_m);
  EXPECT_EQ(e.sigma, 2);
  EXPECT_EQ(with_posts.sigma, 2);
  EXPECT_EQ(e.refused, 1);
  EXPECT_EQ(with_posts.refused_candidates, 1);
  EXPECT_EQ(with_posts.fallbacks, 0);
  EXPECT_TRUE(e.clear);
  EXPECT_NEAR(e.path_clearance, std::min(post_clearance(a2, 0), post_clearance(a2, 1)), 1e-5);
  EXPECT_NEAR(e.target_distance, x2.norm() - b.delta_m, 1e-5);

  // The same state with the larger post left out of the rule's table: the farthest, θ = 0.
  pcdgen::PbscSupervisor<PostsRuleWithoutPost1> without;
  without.settings = b;
  without.sigma = 1;
  without.r_ref = pcdgen::Vec<Posts::nr>(pi / 2);
  without.update(P, G, 0.0, q, v, m, r_d);
  ASSERT_EQ(without.switches.count, 1);
  EXPECT_EQ(without.switches.events[0].sigma, 0);
  EXPECT_EQ(without.switches.events[0].refused, 0);
  EXPECT_EQ(without.refused_candidates, 0);
  EXPECT_NEAR(without.switches.events[0].target_distance, x0.norm() - b.delta_m, 1e-5);
  EXPECT_NEAR(without.switches.events[0].path_clearance, post_clearance(a0, 1), 1e-5);

  // pbsc_conditions reports the same choice without switching.
  pcdgen::PbscSupervisor<Posts> before;
  before.settings = b;
  before.sigma = 1;
  before.r_ref = pcdgen::Vec<Posts::nr>(pi / 2);
  pcdgen::DistanceScratch<Posts> scratch;
  const pcdgen::SwitchEvent c = pcdgen::pbsc_conditions<Posts>(before, P, G, 0.0, q, v, m, scratch);
  EXPECT_EQ(c.sigma, 2);
  EXPECT_EQ(c.refused, 1);
  EXPECT_TRUE(c.clear);
}

// A rule table with one post on the coin's row at (2.6, −0.85), radius 0.1 (inflated 0.4),
// between s and both paths' ends: both run through it.
struct Blocked : Posts {
  static constexpr pcdgen::ClearanceDisc post[] = {{2.6, -0.85, 0.1}};
  static constexpr pcdgen::ClearanceGeometry obstacles{Posts::obstacle_position, 1, post, 1, nullptr, 0, 0.3, 0};
};

// Every member of W refused: the farthest of W all the same (the barrier fallback), counted.
TEST(SwitchRule, NoClearManifoldFallsBackToTheFarthest) {
  const Posts::Params P;
  const Posts::Gains G;
  const double pi = std::numbers::pi;
  pcdgen::Vec<Posts::n> q;
  q << 3.2, -0.85, 0.0, pi / 2;
  const auto on_g1 = [&](double phi) {
    pcdgen::Vec<Posts::n> a = q;
    a(2) = phi;
    return coin_ds(pi / 2, P.p_rho).dot(gradient(P, G, a, 1e-6));
  };
  double lo = -3, hi = 3;
  for (int k = 0; k < 200; ++k) ((on_g1(lo) < 0) == (on_g1(0.5 * (lo + hi)) < 0) ? lo : hi) = 0.5 * (lo + hi);
  q(2) = 0.5 * (lo + hi);
  const Differences d = differences(P, G, q);
  const Eigen::Vector2d p(q(0), q(1));
  for (const double theta : {0.0, pi})  // both paths reach x < 2.6 − 0.4 from x = 3.2 along the row
    ASSERT_LT(point_segment(2.6, -0.85, p, -slice(d, coin_ds(theta, P.p_rho)).head<2>()), 0.4);
  pcdgen::Measures m;
  m.phi_s = Posts::phi_s(P, G, q);
  const pcdgen::Vec<Posts::nv> v = pcdgen::Vec<Posts::nv>::Zero();
  pcdgen::DistanceScratch<Blocked> scratch;
  pcdgen::PbscSupervisor<Blocked> before;
  before.settings = G.pbsc_thresholds;
  before.sigma = 1;
  before.r_ref = pcdgen::Vec<Posts::nr>(pi / 2);
  const pcdgen::SwitchEvent c = pcdgen::pbsc_conditions<Blocked>(before, P, G, 0.0, q, v, m, scratch);
  EXPECT_FALSE(c.clear);
  EXPECT_EQ(c.refused, 2);
  EXPECT_EQ(c.sigma, 0);  // the farthest
  EXPECT_TRUE(c.separated);
  pcdgen::PbscSupervisor<Blocked> s = before;
  s.update(P, G, 0.0, q, v, m, pcdgen::Vec<Posts::nr>(pi / 3));
  ASSERT_EQ(s.switches.count, 1);
  EXPECT_EQ(s.sigma, 0);
  EXPECT_FALSE(s.switches.events[0].clear);
  EXPECT_LT(s.switches.events[0].path_clearance, 0);
  EXPECT_EQ(s.fallbacks, 1);
  EXPECT_EQ(s.refused_candidates, 2);
  EXPECT_EQ(s.blocked, 0);
}

}  // namespace
