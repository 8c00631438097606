// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The clearance of a configuration to the spec's obstacles and between its robots
// (docs/obstacles.md): exact Euclidean distances, no smoothing, so they judge a run and never
// steer it. The generator's analysis, its CSV columns and the simulator's Monte Carlo all call
// these functions, so the three agree to the last bit. Allocation-free: the geometry is tables the
// caller owns.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pcdgen {

struct ClearanceDisc {
  double x, y, radius;
};

// A convex polygon's vertices in either orientation, `count` ≥ 3 of them.
struct ClearancePolygon {
  const std::array<double, 2>* vertices;
  int count;
};

struct ClearanceGeometry {
  const std::array<int, 2>* position = nullptr;  // per robot: the indices of its (x, y) among s
  int robots = 0;
  const ClearanceDisc* discs = nullptr;
  int disc_count = 0;
  const ClearancePolygon* polygons = nullptr;
  int polygon_count = 0;
  double robot_radius = 0;  // each robot's body: a disc about its position
  double separation = 0;    // least centre distance of two robots; 0: none

  bool has_pairs() const { return robots >= 2 && separation > 0; }
  // One clearance per disc, per polygon, and (last) one for the robot pairs.
  int count() const { return disc_count + polygon_count + (has_pairs() ? 1 : 0); }
};

// The lesser of two clearances, NaN if either is: a configuration that is not finite (a run that
// diverged) is never clear.
inline double least_of(double a, double b) {
  if (std::isnan(a)) return a;
  return std::isnan(b) || b < a ? b : a;
}

// Signed distance from (px, py) to a convex polygon: negative inside (minus the depth to the
// nearest edge line), the distance to the nearest edge outside.
inline double polygon_distance(const ClearancePolygon& polygon, double px, double py) {
  if (!std::isfinite(px) || !std::isfinite(py)) return std::numeric_limits<double>::quiet_NaN();
  const auto* v = polygon.vertices;
  const int m = polygon.count;
  double signed_area = 0;
  for (int i = 0; i < m; ++i) signed_area += v[i][0] * v[(i + 1) % m][1] - v[(i + 1) % m][0] * v[i][1];
  const double orientation = signed_area > 0 ? 1 : -1;
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity(), deepest = -nearest;
  for (int i = 0; i < m; ++i) {
    const std::array<double, 2>& a = v[i];
    const std::array<double, 2>& b = v[(i + 1) % m];
    const double ex = b[0] - a[0], ey = b[1] - a[1], length = std::hypot(ex, ey);
    // The outward normal of a counter-clockwise edge is (ey, −ex)/|e|.
    const double h = orientation * (ey * (px - a[0]) - ex * (py - a[1])) / length;
    if (h > 0) inside = false;
    deepest = std::max(deepest, h);
    const double t = std::clamp(((px - a[0]) * ex + (py - a[1]) * ey) / (length * length), 0.0, 1.0);
    nearest = std::min(nearest, std::hypot(px - a[0] - t * ex, py - a[1] - t * ey));
  }
  return inside ? deepest : nearest;
}

// |(dx, dy)|, NaN unless both are finite (std::hypot(∞, NaN) is ∞).
inline double planar_distance(double dx, double dy) {
  return std::isfinite(dx) && std::isfinite(dy) ? std::hypot(dx, dy) : std::numeric_limits<double>::quiet_NaN();
}

// The least clearance [m] of any robot to disc d or polygon p (the centre's distance less the
// obstacle's and the robot's radius; negative inside), and the least centre distance of two
// robots less the separation.
inline double disc_clearance(const ClearanceGeometry& g, int d, const double* s) {
  double least = std::numeric_limits<double>::infinity();
  for (int r = 0; r < g.robots; ++r)
    least = least_of(least, planar_distance(s[g.position[r][0]] - g.discs[d].x, s[g.position[r][1]] - g.discs[d].y) -
                                g.discs[d].radius - g.robot_radius);
  return least;
}

inline double polygon_clearance(const ClearanceGeometry& g, int p, const double* s) {
  double least = std::numeric_limits<double>::infinity();
  for (int r = 0; r < g.robots; ++r)
    least = least_of(least, polygon_distance(g.polygons[p], s[g.position[r][0]], s[g.position[r][1]]) - g.robot_radius);
  return least;
}

inline double pair_clearance(const ClearanceGeometry& g, const double* s) {
  double least = std::numeric_limits<double>::infinity();
  for (int a = 0; a < g.robots; ++a)
    for (int b = a + 1; b < g.robots; ++b)
      least = least_of(
          least, planar_distance(s[g.position[a][0]] - s[g.position[b][0]], s[g.position[a][1]] - s[g.position[b][1]]) -
                     g.separation);
  return least;
}

// out[0 … g.count()): each disc's clearance, each polygon's, then the pairs'.
inline void clearances(const ClearanceGeometry& g, const double* s, double* out) {
  int k = 0;
  for (int d = 0; d < g.disc_count; ++d) out[k++] = disc_clearance(g, d, s);
  for (int p = 0; p < g.polygon_count; ++p) out[k++] = polygon_clearance(g, p, s);
  if (g.has_pairs()) out[k] = pair_clearance(g, s);
}

// The least of all clearances at s (+∞ without obstacles); a NaN among them gives NaN, so a run
// that diverged never counts as clear.
inline double least_clearance(const ClearanceGeometry& g, const double* s) {
  double least = std::numeric_limits<double>::infinity();
  for (int d = 0; d < g.disc_count; ++d) least = least_of(least, disc_clearance(g, d, s));
  for (int p = 0; p < g.polygon_count; ++p) least = least_of(least, polygon_clearance(g, p, s));
  if (g.has_pairs()) least = least_of(least, pair_clearance(g, s));
  return least;
}

}  // namespace pcdgen
