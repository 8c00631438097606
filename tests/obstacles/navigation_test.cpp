// Obstacles (docs/obstacles.md): the critical points of ϕs = ϕ₀ (1 + k_o Σ 1/β) against closed
// forms, the positivity claim, the polygons' smooth distance against the exact one, and the
// clearance columns against distances computed here.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "analysis/navigation.hpp"
#include "model/build_model.hpp"
#include "sim/clearance.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen {
namespace {

// A vertical coin going to the origin with ϕ₀ = ks/2 (x² + y² + φ²) and `obstacles` below control.
std::string coin(const std::string& obstacles, const std::string& potential = "ks/2*(x^2 + y^2 + phi^2)") {
  return "system: coin\n"
         "parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}\n"
         "coordinates: {s: [x, y, phi], r: [theta]}\n"
         "kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2\n"
         "constraints: [dx - rho*cos(theta)*dphi, dy - rho*sin(theta)*dphi]\n"
         "actuation: {inputs: [u_roll, u_steer], tau: {phi: u_roll, theta: u_steer}}\n"
         "control:\n"
         "  target: {x: 0, y: 0, phi: 0, theta: 0}\n"
         "  potential: " +
         potential +
         "\n"
         "  gains: {ks: 2, bs: 1, kp: 1, kd: 1}\n"
         "  obstacles:\n" +
         obstacles;
}

Model model_of(const std::string& text) { return build_model(read_spec_text(text, "test.yaml")); }

// One disc of radius R centred at (a, 0) on the line from the goal: on the far side of the disc,
// on the x axis, ϕ = ks/2 x² (1 + 2Rk/u) with u = (x − a)² − R², and dϕ/dx = 0 reads
// u² + 2Rk(u − x(x − a)) = 0 (after dividing by ks·x); its root beyond a + R is the saddle.
TEST(Navigation, OneDiscSaddleAtItsClosedFormLocation) {
  const double a = 1.0, R = 0.3, k = 0.2, ks = 2;
  const Model m =
      model_of(coin("    position: [x, y]\n    gain: 0.2\n    workspace: [[-1, 3], [-2, 2]]\n"
                    "    discs: [{center: [1, 0], radius: 0.3}]\n"));
  auto f = [&](double x) {
    const double u = (x - a) * (x - a) - R * R;
    return u * u + 2 * R * k * (u - x * (x - a));
  };
  double lo = a + R + 1e-12, hi = 3;
  ASSERT_LT(f(lo), 0);
  ASSERT_GT(f(hi), 0);
  for (int i = 0; i < 200; ++i) (f((lo + hi) / 2) < 0 ? lo : hi) = (lo + hi) / 2;
  const double x_saddle = (lo + hi) / 2;

  const NavigationAnalysis n = analyse_navigation(m);
  ASSERT_TRUE(n.present && n.searched);
  EXPECT_EQ(n.nonnegative, "proved") << n.nonnegative_evidence;
  EXPECT_EQ(n.zero_set_dimension, 0);
  int minima = 0, saddles = 0;
  for (const auto& p : n.points) {
    if (p.kind == "minimum") {
      ++minima;
      EXPECT_NEAR(p.s[0], 0, 1e-8);
      EXPECT_NEAR(p.s[1], 0, 1e-8);
      EXPECT_NEAR(p.phi, 0, 1e-12);
    }
    if (p.kind != "saddle") continue;
    ++saddles;
    EXPECT_NEAR(p.s[0], x_saddle, 1e-7);
    EXPECT_NEAR(p.s[1], 0, 1e-8);
    EXPECT_NEAR(p.s[2], 0, 1e-8);
    EXPECT_EQ(p.index, 1);
    // The negative direction is across the axis: ϕ(x*, y) has a maximum at y = 0 (second
    // difference of the closed form ϕ = ks/2 (x² + y²)(1 + 2Rk/((x − a)² + y² − R²))).
    auto phi = [&](double y) {
      const double r2 = x_saddle * x_saddle + y * y;
      return ks / 2 * r2 * (1 + 2 * R * k / ((x_saddle - a) * (x_saddle - a) + y * y - R * R));
    };
    const double h = 1e-4;
    EXPECT_LT(phi(h) - 2 * phi(0) + phi(-h), 0);
    EXPECT_NEAR(p.phi, phi(0), 1e-9 * phi(0));
  }
  EXPECT_EQ(minima, 1);
  EXPECT_EQ(saddles, 1);
  EXPECT_GT(n.converged, 0);
}

TEST(Navigation, PositivityIsNotDecidedForANonQuadraticPotential) {
  const Model m =
      model_of(coin("    position: [x, y]\n    workspace: [[-1, 3], [-2, 2]]\n"
                    "    discs: [{center: [1, 0], radius: 0.3}]\n",
                    "ks/2*(x^4 + y^2 + phi^2)"));
  const NavigationAnalysis n = analyse_navigation(m);
  EXPECT_EQ(n.nonnegative, "not decided");
  EXPECT_NE(n.nonnegative_evidence.find("not a quadratic form"), std::string::npos) << n.nonnegative_evidence;
}

TEST(Navigation, PositivityIsNotClaimedWhenTheFormIsIndefinite) {
  const Model m =
      model_of(coin("    position: [x, y]\n    workspace: [[-1, 3], [-2, 2]]\n"
                    "    discs: [{center: [1, 0], radius: 0.3}]\n",
                    "ks/2*(x^2 - y^2 + phi^2)"));
  EXPECT_EQ(analyse_navigation(m).nonnegative, "not decided");
}

// The unit square [1, 2]² inflated by ρ = 0.1: the smooth distance's barrier is positive only
// outside the inflated square (exact distance written here), and positive wherever the largest
// half-plane distance exceeds log(4)/p (conservative by at most that margin, never the other way).
TEST(Navigation, PolygonBarrierIsConservative) {
  const Model m =
      model_of(coin("    position: [x, y]\n    robot_radius: 0.1\n    sharpness: 20\n"
                    "    workspace: [[-1, 3], [-1, 3]]\n"
                    "    polygons: [{vertices: [[1, 1], [2, 1], [2, 2], [1, 2]]}]\n"));
  const ObstacleSetup& o = *m.control.obstacles;
  ASSERT_EQ(o.barriers.size(), 1u);
  const GiNaC::exmap values = m.parameter_values();
  int outside = 0, margin_clear = 0;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const double x = 0.5 + i * 2.0 / 40, y = 0.5 + j * 2.0 / 40;
      const double dx = std::max({1 - x, 0.0, x - 2}), dy = std::max({1 - y, 0.0, y - 2});
      const double exact = std::hypot(dx, dy) - 0.1;  // outside the square; ≤ −0.1 inside
      GiNaC::exmap at = values;
      at[m.s[0].symbol] = x, at[m.s[1].symbol] = y;
      const double beta = GiNaC::ex_to<GiNaC::numeric>(o.barriers[0].beta.subs(at).evalf()).to_double();
      if (beta > 0) {
        EXPECT_GT(exact, 0) << x << ", " << y;
        ++outside;
      }
      // LSE − log(m)/p ≥ max_i h_i − log(m)/p: positive once the largest half-plane distance
      // (less ρ) exceeds the margin; near a vertex that is less than the Euclidean distance.
      const double half_plane = std::max({1 - x, x - 2, 1 - y, y - 2}) - 0.1;
      if (half_plane > std::log(4.0) / 20 + 1e-9) {
        EXPECT_GT(beta, 0) << x << ", " << y;
        ++margin_clear;
      }
      const double c = clearances(o, std::vector<double>{x, y, 0}.data())[0];
      if (dx > 0 || dy > 0) {
        EXPECT_NEAR(c, exact, 1e-12);
      }
    }
  EXPECT_GE(outside, margin_clear);
  EXPECT_GT(margin_clear, 800);  // of the 41² points, all but the square and a band about it
}

TEST(Navigation, ClearanceColumnsAreTheDistancesOfEachSample) {
  const Model m =
      model_of(coin("    position: [x, y]\n    robot_radius: 0.05\n    workspace: [[-1, 3], [-2, 2]]\n"
                    "    discs: [{center: [1, 0], radius: 0.3}, {center: [0, 1.5], radius: 0.2}]\n"));
  const std::string csv = "t,x,y,phi,theta\n0,2,0,0,0\n0.5,1.4,0.3,1,0\n1,0,0,0,0\n";
  nlohmann::json summary;
  const std::string out = add_clearance_columns(*m.control.obstacles, 3, csv, summary);
  EXPECT_EQ(out.substr(0, out.find('\n')), "t,x,y,phi,theta,clearance_disc1,clearance_disc2");
  const double d1 = std::hypot(0.4, 0.3) - 0.35;  // the second row is nearest to disc 1
  EXPECT_NEAR(summary["clearance"]["disc1"]["least"].get<double>(), d1, 1e-12);
  EXPECT_DOUBLE_EQ(summary["clearance"]["disc1"]["t"].get<double>(), 0.5);
  EXPECT_NEAR(summary["clearance"]["disc2"]["least"].get<double>(), 1.5 - 0.25, 1e-12);  // the last row
  EXPECT_DOUBLE_EQ(summary["clearance"]["disc2"]["t"].get<double>(), 1);
  EXPECT_EQ(summary["clearance"]["least_to"], "disc1");
  EXPECT_EQ(summary["clearance"]["samples"], 3);
  EXPECT_TRUE(summary["clearance"]["positive"].get<bool>());
  EXPECT_THROW(add_clearance_columns(*m.control.obstacles, 3, "t,x,y,phi\n0,1,zz,0\n", summary), std::runtime_error);
}

}  // namespace
}  // namespace pcdgen

namespace pcdgen {
namespace {

// A square [1, 1.4] × [−0.3, 0.3] between the start side and the goal: in the shadow of its flat
// far face ϕs has a minimum with ϕs > 0 (a trap). On the axis y = 0, φ = 0 the barrier is
// β(x) = (log(e^{p h₁} + e^{p h₂} + 2e^{p h₃}) − log 4)/p with h₁ = x − 1.4 − ρ, h₂ = 1 − x − ρ,
// h₃ = −0.3 − ρ, and ϕ = ks/2 x² (1 + k/β); its minimum beyond the square, found here by golden
// section, is where the search must report the trap.
TEST(Navigation, TrapBehindAFlatFaceIsFoundAndReported) {
  const double p = 20, rho = 0.1, k = 0.1, ks = 2;
  const Model m =
      model_of(coin("    position: [x, y]\n    robot_radius: 0.1\n    gain: 0.1\n"
                    "    workspace: [[-1, 3], [-2, 2]]\n"
                    "    polygons: [{vertices: [[1, -0.3], [1.4, -0.3], [1.4, 0.3], [1, 0.3]]}]\n"));
  auto phi = [&](double x) {
    const double h1 = x - 1.4 - rho, h2 = 1 - x - rho, h3 = -0.3 - rho;
    const double beta = (std::log(std::exp(p * h1) + std::exp(p * h2) + 2 * std::exp(p * h3)) - std::log(4.0)) / p;
    return ks / 2 * x * x * (1 + k / beta);
  };
  double lo = 1.6, hi = 3;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    (phi(a) < phi(b) ? hi : lo) = (phi(a) < phi(b) ? b : a);
  }
  const double x_trap = (lo + hi) / 2;
  const NavigationAnalysis n = analyse_navigation(m);
  int traps = 0;
  for (const auto& q : n.points)
    if (q.kind == "minimum" && q.phi > 1e-9) {
      ++traps;
      EXPECT_NEAR(q.s[0], x_trap, 1e-6);
      EXPECT_NEAR(q.s[1], 0, 1e-8);
      EXPECT_NEAR(q.phi, phi(x_trap), 1e-9 * phi(x_trap));
    }
  EXPECT_EQ(traps, 1);
}

// The coin around two posts (systems/vertical_coin_obstacles.yaml): ϕs = ks/2 (x² + y² + φ²)
// (1 + k Σ 1/βᵢ), βᵢ = (|p − cᵢ|² − Rᵢ²)/(2Rᵢ) with Rᵢ the post's radius plus the robot's, written
// here. A gradient flow of it (Armijo steps, never leaving the free space) from a 20 × 20 grid of
// the workspace ends at the goal from every free start, so the report must list no spurious
// minimum; the descent search of `analyze` must converge and agree.
TEST(Navigation, CoinBetweenTwoPostsHasNoTrap) {
  const double ks = 10, k = 0.2;
  const double posts[2][3] = {{1.35, -0.85, 0.2 + 0.3}, {0.55, -0.25, 0.1 + 0.3}};
  auto phi = [&](const std::array<double, 3>& s, std::array<double, 3>* g) -> double {
    double factor = 1, dfx = 0, dfy = 0;
    for (const auto& [cx, cy, r] : posts) {
      const double beta = ((s[0] - cx) * (s[0] - cx) + (s[1] - cy) * (s[1] - cy) - r * r) / (2 * r);
      if (!(beta > 0)) return INFINITY;
      factor += k / beta;
      dfx -= k * (s[0] - cx) / r / (beta * beta), dfy -= k * (s[1] - cy) / r / (beta * beta);
    }
    const double phi0 = ks / 2 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    if (g) *g = {ks * s[0] * factor + phi0 * dfx, ks * s[1] * factor + phi0 * dfy, ks * s[2] * factor};
    return phi0 * factor;
  };
  int free_starts = 0, at_goal = 0;
  for (int a = 0; a < 20; ++a)
    for (int b = 0; b < 20; ++b) {
      std::array<double, 3> s = {-1.5 + (a + 0.5) / 20 * 5, -3 + (b + 0.5) / 20 * 5, 0}, g{}, g2{}, next{};
      double f = phi(s, &g), step = 0.01;
      if (!std::isfinite(f)) continue;
      ++free_starts;
      for (int it = 0; it < 20000 && f > 1e-14; ++it) {
        const double gg = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        double f2 = INFINITY;
        for (; step > 1e-16; step /= 2) {
          for (int i = 0; i < 3; ++i) next[i] = s[i] - step * g[i];
          f2 = phi(next, &g2);
          if (f2 <= f - 1e-4 * step * gg) break;
        }
        if (step <= 1e-16) break;
        s = next, f = f2, g = g2, step *= 2;
      }
      at_goal += std::hypot(s[0], s[1]) < 1e-4;
    }
  ASSERT_GT(free_starts, 300);
  EXPECT_EQ(at_goal, free_starts);

  const Model m = build_model(read_spec_file(std::string(PCDGEN_SOURCE_DIR) + "/systems/vertical_coin_obstacles.yaml"));
  const NavigationAnalysis n = analyse_navigation(m);
  ASSERT_TRUE(n.searched);
  EXPECT_GT(n.descent_converged, n.starts / 2);
  int minima = 0;
  for (const auto& p : n.points) {
    minima += p.index == 0;
    EXPECT_FALSE(p.index == 0 && p.phi > 1e-9) << "a trap at x = " << p.s[0] << ", y = " << p.s[1];
    std::array<double, 3> g{};
    EXPECT_NEAR(phi({p.s[0], p.s[1], p.s[2]}, &g), p.phi, 1e-9 * std::max(1.0, p.phi));
  }
  EXPECT_EQ(minima, 1);
}

}  // namespace
}  // namespace pcdgen
