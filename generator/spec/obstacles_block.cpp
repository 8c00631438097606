#include "spec/obstacles_block.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>

#include "spec/spec_reader.hpp"
#include "spec/yaml_reader.hpp"

namespace pcdgen {
namespace {

// Lengths beyond a kilometre are no robot's workspace; the bound keeps every square finite.
constexpr double largest_obstacle_length = 1e3;
constexpr std::size_t most_polygon_vertices = 64, most_obstacles = 64;

// The spec reader's accessors (yaml_reader.hpp), with the block's own bounds: lists of at most
// `most` entries, plain numbers within ±1 km, points of the plane.
class ObstaclesReader {
 public:
  explicit ObstaclesReader(const YamlReader& yaml) : yaml_(yaml) {}

  SourceLocation at(const YAML::Node& n) const { return yaml_.at(n); }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& message) const { yaml_.fail(n, message); }
  void expect_map(const YAML::Node& n, const std::string& what) const { yaml_.expect_map(n, what); }
  void expect_list(const YAML::Node& n, const std::string& what, std::size_t most) const {
    yaml_.expect_list(n, what);
    if (n.size() > most)
      fail(n, "'" + what + "' has " + std::to_string(n.size()) + " entries, beyond " + std::to_string(most));
  }
  std::string scalar(const YAML::Node& n, const std::string& what) const { return yaml_.scalar_text(n, what); }
  void check_keys(const YAML::Node& n, const std::vector<std::string>& allowed, const std::string& what) const {
    yaml_.check_keys(n, allowed, "'" + what + "'");
  }
  // A plain decimal number within ±1 km (no expressions: the block is data).
  double number(const YAML::Node& n, const std::string& what) const {
    const std::string text = scalar(n, what);
    std::istringstream in(text);
    double v = 0;
    in >> v;
    if (text.empty() || in.fail() || !in.eof() || !std::isfinite(v))
      fail(n, "'" + what + "' must be a finite number, not '" + text + "'");
    if (std::fabs(v) > largest_obstacle_length)
      fail(n, "'" + what + "' = " + text + " is beyond ±" + std::to_string(static_cast<int>(largest_obstacle_length)));
    return v;
  }
  double positive(const YAML::Node& n, const std::string& what) const {
    const double v = number(n, what);
    if (!(v > 0)) fail(n, "'" + what + "' must be positive");
    // The model writes these as exact decimals to 15 places: a micrometre is the least it keeps.
    if (v < 1e-6) fail(n, "'" + what + "' = " + scalar(n, what) + " is below 1e-6");
    return v;
  }
  std::array<double, 2> point(const YAML::Node& n, const std::string& what) const {
    expect_list(n, what, 2);
    if (n.size() != 2) fail(n, "'" + what + "' is a point [x, y] of the plane");
    return {number(n[0], what), number(n[1], what)};
  }

 private:
  const YamlReader& yaml_;
};

ObstacleDisc read_obstacle_disc(const ObstaclesReader& rd, const YAML::Node& n) {
  const std::string what = "control.obstacles.discs";
  rd.expect_map(n, what + " entry");
  rd.check_keys(n, {"center", "radius"}, what + " entry");
  if (!n["center"] || !n["radius"]) rd.fail(n, "a disc needs 'center' [x, y] and 'radius'");
  ObstacleDisc d;
  d.where = rd.at(n);
  d.center = rd.point(n["center"], what + ".center");
  d.radius = rd.positive(n["radius"], what + ".radius");
  return d;
}

// Strict convexity: every turn the same way and no vertex repeated, so the polygon is the
// intersection of its edges' half-planes (the smooth distance of docs/obstacles.md needs that).
ObstaclePolygon read_obstacle_polygon(const ObstaclesReader& rd, const YAML::Node& n) {
  const std::string what = "control.obstacles.polygons";
  rd.expect_map(n, what + " entry");
  rd.check_keys(n, {"vertices"}, what + " entry");
  if (!n["vertices"]) rd.fail(n, "a polygon needs 'vertices' [[x, y], ...]");
  ObstaclePolygon p;
  p.where = rd.at(n);
  rd.expect_list(n["vertices"], what + ".vertices", most_polygon_vertices);
  for (const auto& v : n["vertices"]) p.vertices.push_back(rd.point(v, what + ".vertices"));
  const std::size_t m = p.vertices.size();
  if (m < 3) rd.fail(n["vertices"], "a polygon needs at least 3 vertices");
  int sign = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const auto& a = p.vertices[i];
    const auto& b = p.vertices[(i + 1) % m];
    const auto& c = p.vertices[(i + 2) % m];
    const double cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
    const double scale = std::hypot(b[0] - a[0], b[1] - a[1]) * std::hypot(c[0] - b[0], c[1] - b[1]);
    if (!(std::fabs(cross) > 1e-12 * scale) || scale == 0)
      rd.fail(n["vertices"][static_cast<int>((i + 1) % m)],
              "polygon vertex " + std::to_string((i + 1) % m + 1) +
                  " is repeated or on a straight line with its neighbours");
    const int s = cross > 0 ? 1 : -1;
    if (sign != 0 && s != sign)
      rd.fail(n["vertices"][static_cast<int>((i + 1) % m)], "the polygon is not convex at vertex " +
                                                                std::to_string((i + 1) % m + 1) +
                                                                " (split it into convex polygons)");
    sign = s;
  }
  // A star (turns all one way, winding twice) passes the turn test: its angles must sum to 2π.
  double turning = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const auto& a = p.vertices[i];
    const auto& b = p.vertices[(i + 1) % m];
    const auto& c = p.vertices[(i + 2) % m];
    turning += std::atan2((b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]),
                          (b[0] - a[0]) * (c[0] - b[0]) + (b[1] - a[1]) * (c[1] - b[1]));
  }
  if (std::fabs(std::fabs(turning) - 2 * M_PI) > 1e-6) rd.fail(n["vertices"], "the polygon winds more than once");
  return p;
}

}  // namespace

ObstaclesSpec read_obstacles_block(const YamlReader& yaml, const YAML::Node& node) {
  const ObstaclesReader rd(yaml);
  const std::string what = "control.obstacles";
  ObstaclesSpec out;
  out.where = rd.at(node);
  rd.expect_map(node, what);
  rd.check_keys(node, {"position", "discs", "polygons", "robot_radius", "separation", "gain", "sharpness", "workspace"},
                what);
  for (const char* key : {"position", "workspace"})
    if (!node[key]) rd.fail(node, "'" + what + "' needs '" + key + "'");
  const YAML::Node position = node["position"];
  rd.expect_list(position, what + ".position", 2);
  if (position.size() != 2) rd.fail(position, "'" + what + ".position' names the plane's two coordinates [x, y]");
  out.position_where = rd.at(position);
  for (int i = 0; i < 2; ++i) {
    out.position[i] = rd.scalar(position[i], what + ".position");
    if (const std::string problem = name_problem(out.position[i]); !problem.empty())
      rd.fail(position[i], "bad coordinate name '" + out.position[i] + "': " + problem);
  }
  if (out.position[0] == out.position[1]) rd.fail(position[1], "'" + what + ".position' names one coordinate twice");
  if (node["discs"]) {
    rd.expect_list(node["discs"], what + ".discs", most_obstacles);
    for (const auto& d : node["discs"]) out.discs.push_back(read_obstacle_disc(rd, d));
  }
  if (node["polygons"]) {
    rd.expect_list(node["polygons"], what + ".polygons", most_obstacles);
    for (const auto& p : node["polygons"]) out.polygons.push_back(read_obstacle_polygon(rd, p));
  }
  if (node["robot_radius"]) {
    out.robot_radius = rd.number(node["robot_radius"], what + ".robot_radius");
    if (out.robot_radius < 0) rd.fail(node["robot_radius"], "'" + what + ".robot_radius' must not be negative");
  }
  if (node["separation"]) {
    out.separation = rd.positive(node["separation"], what + ".separation");
    out.separation_where = rd.at(node["separation"]);
  }
  if (node["gain"]) out.gain = rd.positive(node["gain"], what + ".gain");
  if (node["sharpness"]) out.sharpness = rd.positive(node["sharpness"], what + ".sharpness");
  const YAML::Node box = node["workspace"];
  out.workspace_where = rd.at(box);
  rd.expect_list(box, what + ".workspace", 2);
  if (box.size() != 2) rd.fail(box, "'" + what + ".workspace' is [[x_min, x_max], [y_min, y_max]]");
  for (int i = 0; i < 2; ++i) {
    out.workspace[i] = rd.point(box[i], what + ".workspace");
    if (!(out.workspace[i][0] < out.workspace[i][1]))
      rd.fail(box[i], "'" + what + ".workspace' interval [" + std::to_string(out.workspace[i][0]) + ", " +
                          std::to_string(out.workspace[i][1]) + "] is empty");
  }
  if (out.discs.empty() && out.polygons.empty() && !out.separation && out.robot_radius == 0)
    rd.fail(node, "'" + what + "' has no disc, polygon or separation");
  return out;
}

}  // namespace pcdgen
