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

ClearanceTables::ClearanceTables(const ObstacleSetup& o) {
  for (const auto& [i, j] : o.position) position_.push_back({static_cast<int>(i), static_cast<int>(j)});
  for (const auto& d : o.spec.discs) discs_.push_back({d.center[0], d.center[1], d.radius});
  // The polygons' vertices stay in o.spec, which outlives the tables in every caller.
  for (const auto& p : o.spec.polygons) polygons_.push_back({p.vertices.data(), static_cast<int>(p.vertices.size())});
  geometry_.position = position_.data();
  geometry_.robots = static_cast<int>(position_.size());
  geometry_.discs = discs_.data();
  geometry_.disc_count = static_cast<int>(discs_.size());
  geometry_.polygons = polygons_.data();
  geometry_.polygon_count = static_cast<int>(polygons_.size());
  geometry_.robot_radius = o.spec.robot_radius;
  geometry_.separation = o.separation;
}

std::vector<double> clearances(const ObstacleSetup& o, const double* s) {
  const ClearanceTables tables(o);
  std::vector<double> out(static_cast<std::size_t>(tables.geometry().count()));
  clearances(tables.geometry(), s, out.data());
  return out;
}

}  // namespace pcdgen
