// The 4-robot gap scenarios (docs/obstacles.md) checked against ϕs written out here, independently
// of model/obstacles: ϕs = ks/2 |s − s_d|² (1 + k_o Σ 1/β) with the disc, log-sum-exp polygon and
// pair barriers of the construction, each with its own closed-form gradient. The gradient flow
// ṡ = −∇ϕs of that function, from each spec's simulation.q0, tells which of the two walls has a
// descent path through the opening: the polygon wall holds the robots in front of its flat face
// (what `analyze` reports as spurious minima), the disc-sided opening lets all four through. A
// start near the corner where the disc meets the outer bar flows into a minimum with ϕs > 0, which
// `analyze`'s critical-point search must list and report as a trap.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "analysis/navigation.hpp"
#include "model/build_model.hpp"
#include "report/obstacles_report.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen {
namespace {

using Vec = std::array<double, 8>;  // s = (x1, y1, …, x4, y4)

struct Wall {
  std::vector<std::array<double, 3>> discs;                  // centre x, centre y, radius
  std::vector<std::vector<std::array<double, 2>>> polygons;  // vertices, counter-clockwise
};

// Both specs' numbers: ks = 5, k_o = 0.1, ρ = 0.1, δ = 0.3, p = 20, the unit square of goals.
constexpr double ks = 5, k_o = 0.1, rho = 0.1, delta = 0.3, sharp = 20;
const double goal[8] = {-0.5, 1, 0.5, 1, 0.5, 2, -0.5, 2};
const Vec q0 = {-0.5, -2, 0.5, -2, 0.5, -1, -0.5, -1};

const Wall polygon_wall = {
    {},
    {{{-2.5, -0.1}, {-0.35, -0.1}, {-0.35, 0.1}, {-2.5, 0.1}}, {{0.35, -0.1}, {2.5, -0.1}, {2.5, 0.1}, {0.35, 0.1}}}};
const Wall disc_wall = {
    {{-1.35, 0, 1}, {1.35, 0, 1}},
    {{{-3.5, -0.1}, {-2.2, -0.1}, {-2.2, 0.1}, {-3.5, 0.1}}, {{2.2, -0.1}, {3.5, -0.1}, {3.5, 0.1}, {2.2, 0.1}}}};

// ϕs at s and its gradient; +∞ outside the free space (a barrier ≤ 0).
double phi(const Wall& w, const Vec& s, Vec* grad = nullptr) {
  double phi0 = 0, factor = 1;
  Vec dphi0{}, dfactor{};
  for (int i = 0; i < 8; ++i) phi0 += ks / 2 * (s[i] - goal[i]) * (s[i] - goal[i]), dphi0[i] = ks * (s[i] - goal[i]);
  auto add = [&](double beta, int a, double gx, double gy) {
    factor += k_o / beta;
    dfactor[2 * a] -= k_o * gx / (beta * beta), dfactor[2 * a + 1] -= k_o * gy / (beta * beta);
  };
  for (int a = 0; a < 4; ++a) {
    const double x = s[2 * a], y = s[2 * a + 1];
    for (const auto& [cx, cy, r] : w.discs) {
      const double ri = r + rho, beta = ((x - cx) * (x - cx) + (y - cy) * (y - cy) - ri * ri) / (2 * ri);
      if (!(beta > 0)) return INFINITY;
      add(beta, a, (x - cx) / ri, (y - cy) / ri);
    }
    for (const auto& v : w.polygons) {
      const std::size_t m = v.size();
      std::vector<double> h(m), nx(m), ny(m);
      double top = -INFINITY;
      for (std::size_t i = 0; i < m; ++i) {  // outward normal of a counter-clockwise edge
        const auto& p = v[i];
        const auto& q = v[(i + 1) % m];
        const double len = std::hypot(q[0] - p[0], q[1] - p[1]);
        nx[i] = (q[1] - p[1]) / len, ny[i] = -(q[0] - p[0]) / len;
        h[i] = nx[i] * (x - p[0]) + ny[i] * (y - p[1]) - rho;
        top = std::max(top, h[i]);
      }
      double sum = 0, gx = 0, gy = 0;
      for (std::size_t i = 0; i < m; ++i) {
        const double e = std::exp(sharp * (h[i] - top));
        sum += e, gx += e * nx[i], gy += e * ny[i];
      }
      const double beta = top + std::log(sum) / sharp - std::log(double(m)) / sharp;
      if (!(beta > 0)) return INFINITY;
      add(beta, a, gx / sum, gy / sum);
    }
  }
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      const double dx = s[2 * a] - s[2 * b], dy = s[2 * a + 1] - s[2 * b + 1];
      const double beta = (dx * dx + dy * dy - delta * delta) / (2 * delta);
      if (!(beta > 0)) return INFINITY;
      add(beta, a, dx / delta, dy / delta);
      dfactor[2 * b] += k_o * dx / delta / (beta * beta), dfactor[2 * b + 1] += k_o * dy / delta / (beta * beta);
    }
  if (grad)
    for (int i = 0; i < 8; ++i) (*grad)[i] = factor * dphi0[i] + phi0 * dfactor[i];
  return phi0 * factor;
}

// Steepest descent with Armijo backtracking, never leaving the free space (ϕs = ∞ outside).
Vec flow(const Wall& w, Vec s) {
  Vec g{}, g2{}, next{};
  double f = phi(w, s, &g), step = 0.01;
  for (int it = 0; it < 100000 && f > 1e-12; ++it) {
    double gg = 0;
    for (const double v : g) gg += v * v;
    double f2 = INFINITY;
    for (; step > 1e-16; step /= 2) {
      for (int i = 0; i < 8; ++i) next[i] = s[i] - step * g[i];
      f2 = phi(w, next, &g2);
      if (f2 <= f - 1e-4 * step * gg) break;
    }
    if (step <= 1e-16) break;
    s = next, f = f2, g = g2, step *= 2;
  }
  return s;
}

double gradient_norm(const Wall& w, const Vec& s) {
  Vec g{};
  phi(w, s, &g);
  double n = 0;
  for (const double v : g) n += v * v;
  return std::sqrt(n);
}

// The Hessian's eigenvalues by central differences of the closed-form gradient.
Eigen::VectorXd hessian_eigenvalues(const Wall& w, const Vec& s) {
  Eigen::MatrixXd hess(8, 8);
  const double h = 1e-6;
  for (int j = 0; j < 8; ++j) {
    Vec a = s, b = s, ga{}, gb{};
    a[j] += h, b[j] -= h;
    phi(w, a, &ga), phi(w, b, &gb);
    for (int i = 0; i < 8; ++i) hess(i, j) = (ga[i] - gb[i]) / (2 * h);
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>((hess + hess.transpose()) / 2).eigenvalues();
}

Model load(const std::string& spec) {
  return build_model(read_spec_file(std::string(PCDGEN_SOURCE_DIR) + "/systems/obstacles/" + spec));
}

// The function written here is the spec's ϕs: compared with the model's expression at random
// free points (θ does not enter it).
void expect_same_potential(const Model& m, const Wall& w) {
  ASSERT_EQ(m.ns(), 8u);
  std::mt19937 draw(3);
  std::uniform_real_distribution<double> pos(-3, 3);
  int checked = 0;
  for (int attempt = 0; attempt < 2000 && checked < 6; ++attempt) {
    Vec s{};
    for (double& v : s) v = pos(draw);
    const double mine = phi(w, s);
    if (!std::isfinite(mine)) continue;
    GiNaC::exmap at = m.parameter_values();
    for (unsigned i = 0; i < 8; ++i) at[m.s[i].symbol] = s[i];
    const double theirs = GiNaC::ex_to<GiNaC::numeric>(m.control.phi_s.subs(at).evalf()).to_double();
    EXPECT_NEAR(theirs, mine, 1e-10 * mine) << "draw " << checked;
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

TEST(GapFlow, PolygonWallHoldsTheFormationInFrontOfItsFace) {
  const Model m = load("wmr_formation4_gap.yaml");
  expect_same_potential(m, polygon_wall);
  const Vec end = flow(polygon_wall, q0);
  const double f = phi(polygon_wall, end);
  EXPECT_GT(f, 1) << "the flow from q0 reached the goal";
  EXPECT_LT(gradient_norm(polygon_wall, end), 1e-5 * f);
  EXPECT_GT(hessian_eigenvalues(polygon_wall, end).minCoeff(), 0) << "not a minimum";
  int below = 0;  // robots left below the wall
  for (int a = 0; a < 4; ++a) below += end[2 * a + 1] < -0.1;
  EXPECT_GE(below, 1);
}

TEST(GapFlow, DiscSidedOpeningLetsAllFourThrough) {
  const Model m = load("wmr_formation4_gap_discs.yaml");
  expect_same_potential(m, disc_wall);
  const Vec end = flow(disc_wall, q0);
  EXPECT_LT(phi(disc_wall, end), 1e-9);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(end[i], goal[i], 1e-4) << "coordinate " << i;
}

// Robot 4 (goal (−0.5, 2)) pulled up and to the right into the corner between the left disc and
// the bar beyond it: a minimum of ϕs with ϕs > 0, i.e. the disc-sided spec is not trap-free either.
TEST(GapFlow, CornerBetweenDiscAndBarIsATrap) {
  const Vec start = {-0.4, 1.54, 0.04, -0.68, 0.68, 2.37, -2.62, -0.72};
  const Vec end = flow(disc_wall, start);
  const double f = phi(disc_wall, end);
  EXPECT_GT(f, 50);
  EXPECT_LT(gradient_norm(disc_wall, end), 1e-5 * f);
  EXPECT_GT(hessian_eigenvalues(disc_wall, end).minCoeff(), 0) << "not a minimum";
  EXPECT_LT(end[6], -2.2) << "robot 4 left the corner";  // beyond the disc, under the bar
  EXPECT_LT(end[7], -0.1);
}

// The search of `analyze` (multi-start Newton and, from the same starts, a descent on ϕs) lists the
// corner trap that this file's own gradient flow falls into, at the same point and ϕs, and the
// report withdraws the almost-every-state sentence. The flow's end is within ‖∇ϕs‖/λ_min of the
// minimum (gradient ≤ 1e-5 ϕs ≈ 1e-3, smallest eigenvalue ≈ 12), far inside the 1e-3 m asked.
TEST(GapFlow, AnalyzeListsTheCornerTrap) {
  const Vec start = {-0.4, 1.54, 0.04, -0.68, 0.68, 2.37, -2.62, -0.72};
  const Vec end = flow(disc_wall, start);
  const double f = phi(disc_wall, end);
  ASSERT_GT(f, 50);
  const Model m = load("wmr_formation4_gap_discs.yaml");
  const NavigationAnalysis n = analyse_navigation(m);
  ASSERT_TRUE(n.searched);
  int traps = 0, near = 0;
  for (const auto& p : n.points) {
    if (p.index != 0 || !(p.phi > 1e-9)) continue;
    ++traps;
    // Every listed trap is one of this function's minima: ∇ϕs ≈ 0 and a positive definite
    // Hessian, both by the closed form here.
    Vec s{};
    for (int i = 0; i < 8; ++i) s[i] = p.s[i];
    EXPECT_NEAR(phi(disc_wall, s), p.phi, 1e-9 * p.phi);
    EXPECT_LT(gradient_norm(disc_wall, s), 1e-6 * p.phi);
    EXPECT_GT(hessian_eigenvalues(disc_wall, s).minCoeff(), 0);
    double distance = 0;
    for (int i = 0; i < 8; ++i) distance += (s[i] - end[i]) * (s[i] - end[i]);
    if (std::sqrt(distance) < 1e-3) {
      ++near;
      EXPECT_NEAR(p.phi, f, 1e-6 * f);
    }
  }
  EXPECT_EQ(near, 1) << traps << " traps listed, none at the flow's end";
  const nlohmann::json report = obstacles_json(m, n);
  EXPECT_EQ(report["critical_points"]["spurious_minima"].get<int>(), traps);
  EXPECT_NE(report["critical_points"]["convergence"].get<std::string>().find("does NOT hold"), std::string::npos);
}

// The polygon gap has more critical points than the 20 listed: every minimum is listed before any
// saddle (a trap is never cut for a lower saddle), and the count of traps is over all points found.
TEST(GapFlow, ListBeyondTwentyKeepsTheMinima) {
  const NavigationAnalysis n = analyse_navigation(load("wmr_formation4_gap.yaml"));
  ASSERT_GT(n.points_left_out, 0u);
  ASSERT_EQ(n.points.size(), 20u);
  int listed_traps = 0, listed_zeros = 0;
  for (std::size_t i = 0; i < n.points.size(); ++i) {
    if (n.points[i].index == 0) ++(n.points[i].phi > 1e-9 ? listed_traps : listed_zeros);
    if (i > 0) {
      EXPECT_LE(n.points[i - 1].phi, n.points[i].phi);
    }
  }
  EXPECT_GE(n.spurious_minima, listed_traps);
  // As many minima listed as fit: all of them, or twenty.
  EXPECT_EQ(listed_traps + listed_zeros, std::min(20, n.spurious_minima + listed_zeros));
  EXPECT_GT(n.spurious_minima, 0);
}

}  // namespace
}  // namespace pcdgen
