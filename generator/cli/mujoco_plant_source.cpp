#include "cli/mujoco_plant_source.hpp"

#include <fmt/format.h>

#include "emit/template_renderer.hpp"
#include "pcdgen/version.hpp"

namespace pcdgen::cli {

namespace {

std::string number(double v) { return fmt::format("{:.17g}", v); }

// The bytes of `text` as the inside of a C++ string literal: letters, digits and "_./-" as they
// are, every other byte an octal escape (three digits, so no following character extends it).
// The MJCF path is the user's text, and it reaches C++ source only this way.
std::string string_literal_body(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    const bool plain = (b >= 'a' && b <= 'z') || (b >= 'A' && b <= 'Z') || (b >= '0' && b <= '9') || b == '_' ||
                       b == '.' || b == '/' || b == '-';
    out += plain ? std::string(1, c) : fmt::format("\\{:03o}", b);
  }
  return out;
}

}  // namespace

void set_mujoco_plant_data(const PlantBlock& p, kainjow::mustache::data& data) {
  kainjow::mustache::list joints, actuators, geoms;
  for (const PlantJoint& j : p.joints) {
    kainjow::mustache::data d;
    d.set("coordinate", j.coordinate), d.set("joint", j.joint), d.set("scale", number(j.scale));
    d.set("offset", number(j.offset)), d.set("line", std::to_string(j.where.line));
    d.set("column", std::to_string(j.where.column));
    joints.push_back(d);
  }
  for (const PlantActuator& a : p.actuators) {
    kainjow::mustache::data d;
    d.set("input", a.input), d.set("actuator", a.actuator), d.set("line", std::to_string(a.where.line));
    d.set("column", std::to_string(a.where.column));
    actuators.push_back(d);
  }
  for (const std::string& g : p.slip_geoms) geoms.push_back(kainjow::mustache::data("geom", g));
  data.set("joints", joints), data.set("actuators", actuators), data.set("slip_geoms", geoms);
  data.set("friction", number(p.friction.value_or(0))), data.set("slip_threshold", number(p.slip_threshold));
  data.set("plant_line", std::to_string(p.where.line)), data.set("plant_column", std::to_string(p.where.column));
}

const std::set<std::string>& mujoco_plant_keys() {
  static const std::set<std::string> keys = {
      "joints", "coordinate", "joint",      "scale", "offset",   "line",           "column",     "actuators",
      "input",  "actuator",   "slip_geoms", "geom",  "friction", "slip_threshold", "plant_line", "plant_column"};
  return keys;
}

std::string mujoco_plant_header(const PlantBlock& p, const std::string& system, const std::string& spec_hash) {
  kainjow::mustache::data data;
  data.set("version", PCDGEN_VERSION), data.set("system", system), data.set("spec_hash", spec_hash);
  set_mujoco_plant_data(p, data);
  data.set("mjcf", string_literal_body(p.mjcf));
  data.set("mjcf_line", std::to_string(p.mjcf_where.line));
  data.set("mjcf_column", std::to_string(p.mjcf_where.column));
  std::set<std::string> keys = mujoco_plant_keys();
  keys.insert({"version", "system", "spec_hash", "mjcf", "mjcf_line", "mjcf_column"});
  return render_template("mujoco_plant.hpp.mustache", data, keys);
}

}  // namespace pcdgen::cli
