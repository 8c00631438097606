// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The clearance of a configuration to the spec's obstacles and between its robots
// (docs/obstacles.md): exact Euclidean distances, no smoothing; the controller's ϕs has its own
// smooth barriers, and these judge a run and the PBSC's switches (a switch whose path to its
// manifold is not clear is refused, supervisors.hpp). The generator's analysis, its CSV columns,
// the simulator's Monte Carlo and the supervisor all call these functions, so they agree to the
// last bit. Allocation-free: the geometry is tables the caller owns (the generated Model's
// `obstacles` for the supervisor).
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

  constexpr bool has_pairs() const { return robots >= 2 && separation > 0; }
  // One clearance per disc, per polygon, and (last) one for the robot pairs.
  constexpr int count() const { return disc_count + polygon_count + (has_pairs() ? 1 : 0); }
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

// The least distance from the origin to the segment a + τ·d, τ ∈ [0, 1] (NaN unless finite).
inline double segment_origin_distance(double ax, double ay, double dx, double dy) {
  if (!std::isfinite(ax) || !std::isfinite(ay) || !std::isfinite(dx) || !std::isfinite(dy))
    return std::numeric_limits<double>::quiet_NaN();
  const double dd = dx * dx + dy * dy;
  const double t = dd > 0 ? std::clamp(-(ax * dx + ay * dy) / dd, 0.0, 1.0) : 0.0;
  return std::hypot(ax + t * dx, ay + t * dy);
}

// The least of polygon_distance over the segment from a to b, exactly. Inside the polygon the
// signed distance is max_i h_i, h_i the signed distance to edge i's line, each affine along the
// segment: its least over [0, 1] lies at an end or where two h_i cross. If that least is ≤ 0 the
// segment enters the polygon and it is the answer; otherwise the segment stays outside, crosses
// no edge, and its distance to the polygon is the least distance between it and an edge: from
// one segment's ends to the other.
inline double polygon_segment_distance(const ClearancePolygon& polygon, double ax, double ay, double bx, double by) {
  if (!std::isfinite(ax) || !std::isfinite(ay) || !std::isfinite(bx) || !std::isfinite(by))
    return std::numeric_limits<double>::quiet_NaN();
  const auto* v = polygon.vertices;
  const int m = polygon.count;
  double signed_area = 0;
  for (int i = 0; i < m; ++i) signed_area += v[i][0] * v[(i + 1) % m][1] - v[(i + 1) % m][0] * v[i][1];
  const double orientation = signed_area > 0 ? 1 : -1;
  const auto height = [&](int i, double px, double py) {
    const std::array<double, 2>& p = v[i];
    const std::array<double, 2>& q = v[(i + 1) % m];
    const double ex = q[0] - p[0], ey = q[1] - p[1];
    return orientation * (ey * (px - p[0]) - ex * (py - p[1])) / std::hypot(ex, ey);
  };
  const auto deepest_at = [&](double t) {
    double deepest = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < m; ++i) deepest = std::max(deepest, height(i, ax + t * (bx - ax), ay + t * (by - ay)));
    return deepest;
  };
  double depth = std::min(deepest_at(0), deepest_at(1));
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j) {
      const double hi0 = height(i, ax, ay), hj0 = height(j, ax, ay);
      const double slope = (height(i, bx, by) - hi0) - (height(j, bx, by) - hj0);
      if (slope == 0) continue;
      const double t = (hj0 - hi0) / slope;
      if (t > 0 && t < 1) depth = std::min(depth, deepest_at(t));
    }
  if (depth <= 0) return depth;
  const auto to_segment = [](double px, double py, double sx, double sy, double ex, double ey) {
    return segment_origin_distance(sx - px, sy - py, ex - sx, ey - sy);
  };
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {
    const std::array<double, 2>& p = v[i];
    const std::array<double, 2>& q = v[(i + 1) % m];
    nearest = std::min({nearest, to_segment(ax, ay, p[0], p[1], q[0], q[1]), to_segment(bx, by, p[0], p[1], q[0], q[1]),
                        to_segment(p[0], p[1], ax, ay, bx, by), to_segment(q[0], q[1], ax, ay, bx, by)});
  }
  return nearest;
}

// The least clearance over the straight path s0 → s1 (every coordinate of s linear in τ ∈ [0, 1],
// so each robot's position moves along a segment and each pair's difference too): exactly the
// least over τ of least_clearance at s0 + τ(s1 − s0), NaN if an end is not finite.
inline double segment_clearance(const ClearanceGeometry& g, const double* s0, const double* s1) {
  double least = std::numeric_limits<double>::infinity();
  const auto x0 = [&](int r) { return s0[g.position[r][0]]; };
  const auto y0 = [&](int r) { return s0[g.position[r][1]]; };
  const auto dx = [&](int r) { return s1[g.position[r][0]] - s0[g.position[r][0]]; };
  const auto dy = [&](int r) { return s1[g.position[r][1]] - s0[g.position[r][1]]; };
  for (int r = 0; r < g.robots; ++r) {
    for (int d = 0; d < g.disc_count; ++d)
      least = least_of(least, segment_origin_distance(x0(r) - g.discs[d].x, y0(r) - g.discs[d].y, dx(r), dy(r)) -
                                  g.discs[d].radius - g.robot_radius);
    for (int p = 0; p < g.polygon_count; ++p)
      least = least_of(
          least, polygon_segment_distance(g.polygons[p], x0(r), y0(r), x0(r) + dx(r), y0(r) + dy(r)) - g.robot_radius);
  }
  if (g.has_pairs())
    for (int a = 0; a < g.robots; ++a)
      for (int b = a + 1; b < g.robots; ++b)
        least = least_of(
            least, segment_origin_distance(x0(a) - x0(b), y0(a) - y0(b), dx(a) - dx(b), dy(a) - dy(b)) - g.separation);
  return least;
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

// The approach to a run's first contact. The barrier of ϕs keeps the clearance positive only for
// the command it asks for, which grows without bound at contact; where an actuator clipped that
// command on the way in, the braking the barrier needed was not available, and the contact says
// nothing about the barrier (docs/obstacles.md, "Contacts under saturation"). The approach is the
// samples since the clearance last rose, up to and with the first one that is not positive.
struct ContactApproach {
  bool touched = false;
  double t = std::numeric_limits<double>::quiet_NaN();  // the first sample whose clearance is ≤ 0 or not finite
  long approach_samples = 0;                            // samples of the approach
  long clipped_samples = 0;  // of them, those where some applied input differed from its command

  // One logged sample: its time, least clearance, and whether an input was clipped there.
  void observe(double time, double clearance, bool clipped) noexcept {
    if (touched) return;
    if (clearance > previous_) approach_samples = clipped_samples = 0;
    previous_ = clearance;
    ++approach_samples;
    clipped_samples += clipped ? 1 : 0;
    if (!(clearance > 0)) touched = true, t = time;
  }

 private:
  double previous_ = std::numeric_limits<double>::infinity();
};

// Whether an applied input differs from its command beyond round-off: an actuator's limit, its
// torque-speed line, or the loop's own clip acted on it.
inline bool input_clipped(double commanded, double applied) noexcept {
  return !(std::abs(commanded - applied) <= 1e-9 * std::max(1.0, std::abs(commanded)));
}

}  // namespace pcdgen
