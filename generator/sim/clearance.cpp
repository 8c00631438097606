#include "sim/clearance.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace pcdgen {

std::string add_clearance_columns(const ObstacleSetup& o, unsigned ns, const std::string& csv,
                                  nlohmann::json& summary) {
  const std::vector<std::string> names = clearance_names(o);
  std::vector<double> least(names.size(), std::numeric_limits<double>::infinity()), at(names.size(), 0);
  std::string out;
  out.reserve(csv.size() + csv.size() / 4);
  std::vector<double> s(ns);
  std::size_t start = 0, line = 0, samples = 0;
  while (start < csv.size()) {
    std::size_t end = csv.find('\n', start);
    if (end == std::string::npos) end = csv.size();
    const std::string_view row(csv.data() + start, end - start);
    out.append(row);
    if (line == 0) {
      for (const auto& name : names) out += ",clearance_" + name;
    } else if (!row.empty()) {
      // t, then the coordinates: s is fields 1 … ns.
      const char* p = row.data();
      const char* const last = row.data() + row.size();
      double t = 0;
      for (unsigned k = 0; k <= ns; ++k) {
        double v = 0;
        const auto r = std::from_chars(p, last, v);
        if (r.ec != std::errc() || (r.ptr != last && *r.ptr != ','))
          throw std::runtime_error(
              fmt::format("the simulator's CSV row {} has no number in field {}", line + 1, k + 1));
        (k == 0 ? t : s[k - 1]) = v;
        p = r.ptr + (r.ptr != last);
      }
      const std::vector<double> c = clearances(o, s.data());
      for (std::size_t k = 0; k < c.size(); ++k) {
        char text[32];
        const auto w = std::to_chars(text, text + sizeof text, c[k]);
        out += ',';
        out.append(text, w.ptr);
        if (!(c[k] >= least[k])) least[k] = c[k], at[k] = t;  // a NaN counts as the least
      }
      ++samples;
    }
    out += '\n';
    start = end + 1;
    ++line;
  }
  nlohmann::json j;
  double overall = std::numeric_limits<double>::infinity();
  std::string which;
  for (std::size_t k = 0; k < names.size(); ++k) {
    j[names[k]] = {{"least", std::isfinite(least[k]) ? nlohmann::json(least[k]) : nlohmann::json()}, {"t", at[k]}};
    if (!(least[k] >= overall)) overall = least[k], which = names[k];
  }
  j["least"] = std::isfinite(overall) ? nlohmann::json(overall) : nlohmann::json();
  j["least_to"] = which;
  j["samples"] = samples;
  j["positive"] = samples > 0 && overall > 0;
  summary["clearance"] = j;
  return out;
}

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
