#include "emit/obstacle_tables.hpp"

#include <charconv>

namespace pcdgen {

namespace {

std::string shortest(double v) {
  char text[32];
  const auto w = std::to_chars(text, text + sizeof text, v);
  return std::string(text, w.ptr);
}

kainjow::mustache::data point(const std::string& x, const std::string& y) {
  kainjow::mustache::data d;
  d.set("x", x), d.set("y", y);
  return d;
}

}  // namespace

kainjow::mustache::data obstacle_tables(const ObstacleSetup& o) {
  kainjow::mustache::list position, discs, polygons;
  for (const auto& [i, j] : o.position) position.push_back(point(std::to_string(i), std::to_string(j)));
  for (const auto& d : o.spec.discs) {
    kainjow::mustache::data disc = point(shortest(d.center[0]), shortest(d.center[1]));
    disc.set("radius", shortest(d.radius));
    discs.push_back(disc);
  }
  for (std::size_t k = 0; k < o.spec.polygons.size(); ++k) {
    kainjow::mustache::list vertices;
    for (const auto& v : o.spec.polygons[k].vertices) vertices.push_back(point(shortest(v[0]), shortest(v[1])));
    kainjow::mustache::data polygon;
    polygon.set("index", std::to_string(k)), polygon.set("vertices", vertices);
    polygon.set("count", std::to_string(o.spec.polygons[k].vertices.size()));
    polygons.push_back(polygon);
  }
  kainjow::mustache::data t;
  t.set("position", position), t.set("robots", std::to_string(o.position.size()));
  t.set("has_discs", !o.spec.discs.empty()), t.set("discs", discs);
  t.set("discs_table", o.spec.discs.empty() ? "nullptr" : "kDiscs");
  t.set("disc_count", std::to_string(o.spec.discs.size()));
  t.set("has_polygons", !o.spec.polygons.empty()), t.set("polygons", polygons);
  t.set("polygons_table", o.spec.polygons.empty() ? "nullptr" : "kPolygons");
  t.set("polygon_count", std::to_string(o.spec.polygons.size()));
  t.set("robot_radius", shortest(o.spec.robot_radius)), t.set("separation", shortest(o.separation));
  return t;
}

const std::set<std::string>& obstacle_table_tags() {
  static const std::set<std::string> tags = {
      "obstacles",     "position",     "x",         "y",     "robots",   "has_discs", "discs",        "radius",
      "discs_table",   "disc_count",   "polygons",  "index", "vertices", "count",     "has_polygons", "polygons_table",
      "polygon_count", "robot_radius", "separation"};
  return tags;
}

}  // namespace pcdgen
