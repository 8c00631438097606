// pcdgen design (Theorem 4 made constructive) against closed forms and brute force computed here,
// independently of the code under test: Ds from the paper's formulas, distances by sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "analysis/excitation.hpp"
#include "analysis/front_half.hpp"
#include "design/design.hpp"

namespace pcdgen {
namespace {

constexpr double pi = std::numbers::pi;

struct System {
  Model model;
  Decomposition d;
  ControlTerms terms;
};

System load(const std::string& path) {
  FrontHalf f = front_half(std::string(PCDGEN_SOURCE_DIR) + "/" + path);
  return {std::move(f.model), std::move(f.decomposition), std::move(f.control)};
}

// The coin with the paper's hand-chosen switching set θ ∈ {0, π/2, π} in place of the spec's
// (which is design's own set: comparing the design with it would compare it with itself).
System coin_with_the_papers_set() {
  std::ifstream in(std::string(PCDGEN_SOURCE_DIR) + "/systems/vertical_coin.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string spec = text.str();
  const std::string from = "switching: [{theta: -1.121689944}, {theta: 0.9727051589}, {theta: 3.067100261}]";
  const std::size_t at = spec.find(from);
  EXPECT_NE(at, std::string::npos) << "the coin spec's switching line";
  if (at != std::string::npos) spec.replace(at, from.size(), "switching: [{theta: 0}, {theta: pi/2}, {theta: pi}]");
  FrontHalf f = front_half_of_text(spec, "vertical_coin_papers_set.yaml");
  return {std::move(f.model), std::move(f.decomposition), std::move(f.control)};
}

DesignOptions options() {
  DesignOptions o;
  o.starts = 6;
  return o;
}

// Paper Sec. V-B: Ds = [ρ cos θ; ρ sin θ; 1] (ρ = 1 in the spec), K = ks I with the spec's ks.
Eigen::Vector3d coin_Ds(double theta) { return {std::cos(theta), std::sin(theta), 1.0}; }

// Full column rank of the stacked Ds(r_σ)ᵀK, i.e. the manifolds G_σ meet only at s_d.
bool meet_only_at_target(const std::vector<Eigen::VectorXd>& normals) {
  Eigen::MatrixXd N(normals.size(), normals[0].size());
  for (std::size_t k = 0; k < normals.size(); ++k) N.row(static_cast<Eigen::Index>(k)) = normals[k].transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(N);
  const Eigen::VectorXd sv = svd.singularValues();
  return sv.size() == N.cols() && sv.minCoeff() > 1e-6 * sv.maxCoeff();
}

// The coin's ks as its PBSC uses it, from the spec (K = ks I in the closed forms below): the
// per-controller value where the spec has one (the tuned settings do), else the shared one.
double coin_ks(const Model& model) {
  for (const auto& [name, value] : model.control.pbsc.gains)
    if (name == "ks") return value;
  for (const auto& g : model.control.gains)
    if (g.name.name == "ks") return g.value;
  ADD_FAILURE() << "the coin spec has no ks";
  return 0;
}

TEST(SwitchingDesign, CoinDesignIsTheEquilateralTriangleAndBeatsTheHandChosenSet) {
  const System s = coin_with_the_papers_set();
  const double ks = coin_ks(s.model);
  const SwitchingDesign w = design_switching_set(s.model, s.d, options());
  ASSERT_TRUE(w.evaluated) << w.reason;
  ASSERT_EQ(w.points.size(), 3u);
  EXPECT_GE(w.margin, w.hand_margin * (1 - 1e-9));
  // det Σ vᵢvᵢᵀ = det[vᵢ]² = (2 · area of the triangle on the unit circle)², largest for the
  // equilateral triangle: (3√3/2)² = 27/4. With K = ks I: log det G = 6 log ks + log 27/4.
  EXPECT_NEAR(w.log_det, 6 * std::log(ks) + std::log(27.0 / 4.0), 1e-6);
  for (std::size_t i = 0; i < 3; ++i) {
    const double gap = std::remainder(w.points[(i + 1) % 3](0) - w.points[i](0), 2 * pi);
    EXPECT_NEAR(std::abs(gap), 2 * pi / 3, 1e-4);
    EXPECT_GE(w.points[i](0), -pi);
    EXPECT_LE(w.points[i](0), pi);
  }
  // λ_min of the equilateral design: G = ks² diag(3/2, 3/2, 3); the hand set's is ks² (2 − √2).
  EXPECT_NEAR(w.margin, ks * ks * 1.5, 1e-3);
  EXPECT_NEAR(w.hand_margin, ks * ks * (2 - std::sqrt(2.0)), 1e-6);
  std::vector<Eigen::VectorXd> normals;
  for (const auto& r : w.points) normals.push_back(ks * coin_Ds(r(0)));
  EXPECT_TRUE(meet_only_at_target(normals));
  EXPECT_TRUE(w.separated);
}

// The candidate sets (`tune --switching-candidates`): the design first, then the other distinct
// local optima. The coin's optima are the equilateral triangle in any rotation (log det is
// invariant under a common rotation of θ, as det[vᵢ]² is), so every candidate has the closed
// form's log det and gaps of 2π/3, and no two are the same set.
TEST(SwitchingDesign, CoinCandidateSetsAreDistinctRotationsOfTheTriangle) {
  const System s = load("systems/vertical_coin.yaml");
  const double ks = coin_ks(s.model);
  const SwitchingDesign w = design_switching_set(s.model, s.d, options());
  ASSERT_TRUE(w.evaluated) << w.reason;
  ASSERT_GE(w.candidates.size(), 2u);
  ASSERT_EQ(w.candidate_log_dets.size(), w.candidates.size());
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(w.candidates[0][i](0), w.points[i](0));
  for (std::size_t c = 0; c < w.candidates.size(); ++c) {
    const auto& set = w.candidates[c];
    ASSERT_EQ(set.size(), 3u);
    EXPECT_NEAR(w.candidate_log_dets[c], 6 * std::log(ks) + std::log(27.0 / 4.0), 1e-6) << c;
    for (std::size_t i = 0; i < 3; ++i)
      EXPECT_NEAR(std::abs(std::remainder(set[(i + 1) % 3](0) - set[i](0), 2 * pi)), 2 * pi / 3, 1e-4) << c;
    for (std::size_t d = 0; d < c; ++d) {
      double apart = 0;
      for (std::size_t i = 0; i < 3; ++i) apart = std::max(apart, std::abs(set[i](0) - w.candidates[d][i](0)));
      EXPECT_GT(apart, 1e-3) << c << " repeats " << d;
    }
  }
}

TEST(SwitchingDesign, HoppingRobotDesignSitsAtTheLegLengthBounds) {
  const System s = load("systems/hopping_robot.yaml");
  const SwitchingDesign w = design_switching_set(s.model, s.d, options());
  ASSERT_TRUE(w.evaluated) << w.reason;
  ASSERT_EQ(w.points.size(), 2u);
  EXPECT_GE(w.margin, w.hand_margin * (1 - 1e-9));
  // Ds = [ml l²; −Ib]: det Σ = Ib² ml² (l₁² − l₂²)², largest at the ends of [d, (1 + α) d].
  EXPECT_NEAR(w.points[0](0), 0.5, 1e-9);
  EXPECT_NEAR(w.points[1](0), 1.5, 1e-9);
  const Eigen::Vector2d k(47 * 0.15, 47);
  std::vector<Eigen::VectorXd> normals;
  for (const auto& r : w.points) normals.push_back(k.cwiseProduct(Eigen::Vector2d(r(0) * r(0), -0.5)));
  EXPECT_TRUE(meet_only_at_target(normals));
}

TEST(SwitchingDesign, TooFewPointsForTheDirectionsIsReported) {
  const System s = load("systems/vertical_coin.yaml");
  DesignOptions o = options();
  o.points = 2;  // two planes in R³ meet along a line
  const SwitchingDesign w = design_switching_set(s.model, s.d, o);
  EXPECT_FALSE(w.evaluated);
  EXPECT_NE(w.reason.find("at least 3 are needed"), std::string::npos) << w.reason;
}

// Hopping robot, quadratic ϕs: G_σ are lines through s_d with normals nσ = K Ds(lσ). On G_σ at
// the level ϕs = δo the point is at ±α uσ (uσ ⊥ nσ), and dist to G_σ' = |nσ'ᵀ s| / |nσ'|.
TEST(Separation, HoppingRobotMatchesTheClosedFormForLines) {
  const System s = load("systems/hopping_robot.yaml");
  const auto points = spec_switching_points(s.model);
  const SeparationDistance D = separation_distance(s.model, s.d, s.terms, points, options());
  ASSERT_TRUE(D.evaluated) << D.reason;
  const Eigen::Vector2d kdiag(47 * 0.15, 47);
  const double delta_o = 0.03;
  double expected = INFINITY;
  for (int sigma = 0; sigma < 2; ++sigma) {
    const double l = points[sigma](0), lo = points[1 - sigma](0);
    const Eigen::Vector2d n = kdiag.cwiseProduct(Eigen::Vector2d(l * l, -0.5));
    const Eigen::Vector2d no = kdiag.cwiseProduct(Eigen::Vector2d(lo * lo, -0.5));
    const Eigen::Vector2d u = Eigen::Vector2d(-n(1), n(0)).normalized();
    const double alpha = std::sqrt(2 * delta_o / u.dot(kdiag.cwiseProduct(u)));
    expected = std::min(expected, std::abs(no.dot(alpha * u)) / no.norm());
  }
  EXPECT_NEAR(D.D, expected, 1e-6 * expected);
  EXPECT_DOUBLE_EQ(D.delta_o, delta_o);
}

// Coin: G_σ are planes through the origin; on each, the level set is a circle of radius
// √(2δo/ks); sample it and take the distance to the farthest other plane.
TEST(Separation, CoinMatchesBruteForceOverTheLevelCircle) {
  const System s = load("systems/vertical_coin.yaml");
  const auto points = spec_switching_points(s.model);
  const SeparationDistance D = separation_distance(s.model, s.d, s.terms, points, options());
  ASSERT_TRUE(D.evaluated) << D.reason;
  const double radius = std::sqrt(2 * s.model.control.pbsc.stop.value.phi / coin_ks(s.model));  // δo, the spec's
  double expected = INFINITY;
  for (std::size_t sigma = 0; sigma < points.size(); ++sigma) {
    const Eigen::Vector3d n = coin_Ds(points[sigma](0)).normalized();
    const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    for (int k = 0; k < 20000; ++k) {
      const double a = 2 * pi * k / 20000;
      const Eigen::Vector3d x = radius * (std::cos(a) * e1 + std::sin(a) * e2);
      double far = 0;
      for (std::size_t o = 0; o < points.size(); ++o)
        if (o != sigma) far = std::max(far, std::abs(coin_Ds(points[o](0)).normalized().dot(x)));
      expected = std::min(expected, far);
    }
  }
  // Sampling overestimates a minimum by up to slope x half-step (~1e-5 here); the optimiser,
  // finding the minimum itself, may only be below the sampled value.
  EXPECT_NEAR(D.D, expected, 2e-5);
  EXPECT_LE(D.D, expected + 1e-9);
  EXPECT_GT(D.D, 0);
}

// Non-quadratic ϕs = 7/2 θb² + 47/2 θl² + 25 θb⁴: G_σ is the curve θl = fσ(θb) with
// fσ(θb) = ml lσ² (7 θb + 100 θb³) / (47 Ib). Brute force over both curves.
TEST(Separation, NonQuadraticPotentialMatchesBruteForceOverTheCurves) {
  const System s = load("tests/design/specs/hopping_quartic.yaml");
  const auto points = spec_switching_points(s.model);
  const SeparationDistance D = separation_distance(s.model, s.d, s.terms, points, options());
  ASSERT_TRUE(D.evaluated) << D.reason;
  const Excitation e = analyse_excitation(s.model, s.d);
  EXPECT_FALSE(e.switching_set.weighted);  // ϕs not quadratic: the Gramian is unweighted
  auto f = [&](std::size_t sigma, double b) {
    const double l = points[sigma](0);
    return l * l * (7 * b + 100 * b * b * b) / (47 * 0.5);
  };
  auto phi = [](double b, double l) { return 3.5 * b * b + 23.5 * l * l + 25 * b * b * b * b; };
  const double phi_max = phi(0.6, -0.4);
  const int n = 6000;
  double expected = INFINITY;
  for (std::size_t sigma = 0; sigma < 2; ++sigma) {
    for (int i = 0; i <= n; ++i) {
      const double b = -1.0 + 2.0 * i / n;
      const double l = f(sigma, b), level = phi(b, l);
      if (level < 0.03 || level > phi_max) continue;
      double nearest = INFINITY;  // distance to the other curve
      for (int j = 0; j <= n; ++j) {
        const double bo = -1.0 + 2.0 * j / n;
        nearest = std::min(nearest, std::hypot(b - bo, l - f(1 - sigma, bo)));
      }
      expected = std::min(expected, nearest);
    }
  }
  // The grid resolves D to about its spacing (3e-4 in θb, more along the steep curve).
  EXPECT_NEAR(D.D, expected, 2e-3);
  EXPECT_LE(D.D, expected + 1e-9);  // and the optimiser never does worse than the grid
}

// Profile gains for l_o = lc + a sin(w t) on [0, 2 s): the Gramian's determinant is
// K-weighted Ib² Var(l²); search the box on a grid, within the shape bounds, and compare.
TEST(ProfileDesign, BeatsTheHandChosenGainsAndAGridSearch) {
  const System s = load("tests/design/specs/hopping_quartic.yaml");
  const ProfileDesign p = design_profile(s.model, s.d, options());
  ASSERT_TRUE(p.evaluated) << p.reason;
  ASSERT_EQ(p.names, (std::vector<std::string>{"lc", "a", "w"}));
  EXPECT_GE(p.log_det, p.hand_log_det);
  EXPECT_GE(p.margin, p.hand_margin * (1 - 1e-9));
  auto log_det = [](double lc, double a, double w) {  // ϕs not quadratic: unweighted Ds Dsᵀ
    double m2 = 0, m4 = 0;
    for (int k = 0; k < 400; ++k) {
      const double l = lc + a * std::sin(w * k * 2.0 / 400), l2 = l * l;
      m2 += l2 / 400, m4 += l2 * l2 / 400;
    }
    return std::log(0.25 * (m4 - m2 * m2));
  };
  double best = -INFINITY;
  for (int i = 0; i <= 40; ++i)
    for (int j = 1; j <= 40; ++j)
      for (int k = 0; k <= 50; ++k) {
        const double lc = 0.5 + i / 40.0, a = 0.5 * j / 40.0, w = 1 + 5.0 * k / 50;
        if (lc - a < 0.5 - 1e-12 || lc + a > 1.5 + 1e-12) continue;
        best = std::max(best, log_det(lc, a, w));
      }
  EXPECT_GE(p.log_det, best - 1e-6);
  EXPECT_NEAR(p.log_det, log_det(p.values[0], p.values[1], p.values[2]), 1e-9);
  // The designed profile stays inside l ∈ [0.5, 1.5] at every instant, not only the nodes.
  for (int k = 0; k <= 20000; ++k) {
    const double l = p.values[0] + p.values[1] * std::sin(p.values[2] * 2.0 * k / 20000);
    EXPECT_GE(l, 0.5 - 1e-6);
    EXPECT_LE(l, 1.5 + 1e-6);
  }
}

}  // namespace
}  // namespace pcdgen
