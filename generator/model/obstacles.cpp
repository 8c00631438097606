#include "model/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcdgen {

GiNaC::ex obstacle_rational(double v) {
  for (int k = 0; k <= 15; ++k) {
    const double scale = std::pow(10.0, k), r = std::round(v * scale);
    if (r / scale == v || k == 15) return GiNaC::numeric(static_cast<long>(r)) / GiNaC::pow(GiNaC::numeric(10), k);
  }
  return 0;
}

std::vector<std::string> clearance_names(const ObstacleSetup& o) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < o.spec.discs.size(); ++i) out.push_back("disc" + std::to_string(i + 1));
  for (std::size_t i = 0; i < o.spec.polygons.size(); ++i) out.push_back("polygon" + std::to_string(i + 1));
  if (o.position.size() >= 2 && o.separation > 0) out.push_back("robots");
  return out;
}

double polygon_distance(const ObstaclePolygon& polygon, const std::array<double, 2>& p) {
  const auto& v = polygon.vertices;
  const std::size_t m = v.size();
  double signed_area = 0;
  for (std::size_t i = 0; i < m; ++i) signed_area += v[i][0] * v[(i + 1) % m][1] - v[(i + 1) % m][0] * v[i][1];
  const double orientation = signed_area > 0 ? 1 : -1;
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity(), deepest = -nearest;
  for (std::size_t i = 0; i < m; ++i) {
    const auto& a = v[i];
    const auto& b = v[(i + 1) % m];
    const double ex = b[0] - a[0], ey = b[1] - a[1], length = std::hypot(ex, ey);
    // Outward normal of a counter-clockwise edge is (ey, −ex)/|e|.
    const double h = orientation * (ey * (p[0] - a[0]) - ex * (p[1] - a[1])) / length;
    if (h > 0) inside = false;
    deepest = std::max(deepest, h);
    const double t = std::clamp(((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / (length * length), 0.0, 1.0);
    nearest = std::min(nearest, std::hypot(p[0] - a[0] - t * ex, p[1] - a[1] - t * ey));
  }
  return inside ? deepest : nearest;
}

std::vector<double> clearances(const ObstacleSetup& o, const double* s) {
  std::vector<double> out;
  const double inf = std::numeric_limits<double>::infinity();
  const double radius = o.spec.robot_radius;
  for (const auto& d : o.spec.discs) {
    double least = inf;
    for (const auto& [i, j] : o.position)
      least = std::min(least, std::hypot(s[i] - d.center[0], s[j] - d.center[1]) - d.radius - radius);
    out.push_back(least);
  }
  for (const auto& poly : o.spec.polygons) {
    double least = inf;
    for (const auto& [i, j] : o.position) least = std::min(least, polygon_distance(poly, {s[i], s[j]}) - radius);
    out.push_back(least);
  }
  if (o.position.size() >= 2 && o.separation > 0) {
    double least = inf;
    for (std::size_t a = 0; a < o.position.size(); ++a)
      for (std::size_t b = a + 1; b < o.position.size(); ++b)
        least = std::min(
            least, std::hypot(s[o.position[a][0]] - s[o.position[b][0]], s[o.position[a][1]] - s[o.position[b][1]]) -
                       o.separation);
    out.push_back(least);
  }
  return out;
}

}  // namespace pcdgen
