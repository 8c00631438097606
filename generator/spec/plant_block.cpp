#include "spec/plant_block.hpp"

#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "pcdgen/mjcf_path.hpp"
#include "spec/yaml_reader.hpp"

namespace pcdgen {
namespace fs = std::filesystem;

namespace {

// An MJCF identifier (a joint, actuator or geom name), checked before it reaches MuJoCo's lookup.
std::string mjcf_name(const YamlReader& rd, const YAML::Node& n, const std::string& what) {
  const std::string name = rd.scalar_text(n, what);
  if (const std::string problem = mjcf_name_problem(name); !problem.empty())
    rd.fail(n, "'" + what + "' = '" + elide_middle(name, 80) + "' is not accepted: " + problem);
  return name;
}

// Whether `name` is one of `names`, or (with agents > 0) one of them followed by an agent index.
bool declared(const std::string& name, const std::vector<std::string>& names, int agents) {
  for (const auto& base : names) {
    if (agents == 0) {
      if (name == base) return true;
      continue;
    }
    if (name.size() <= base.size() || name.compare(0, base.size(), base) != 0) continue;
    const std::string index = name.substr(base.size());
    if (index[0] == '0' || index.size() > 5 || !std::all_of(index.begin(), index.end(), ::isdigit)) continue;
    if (std::stoi(index) <= agents) return true;
  }
  return false;
}

// The MJCF's path as written: relative, no '..', only letters, digits, '_', '-', '.' and '/'.
void check_mjcf_text(const YamlReader& rd, const YAML::Node& n, const std::string& text) {
  if (text.empty()) rd.fail(n, "'plant.mjcf' is empty");
  if (text.size() > 1024) rd.fail(n, "'plant.mjcf' is longer than 1024 characters");
  for (const char c : text)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.' && c != '/')
      rd.fail(n, "'plant.mjcf' = '" + escape_control(elide_middle(text, 80)) +
                     "' has a character other than letters, digits, '_', '-', '.' and '/'");
  const fs::path relative(text);
  if (relative.is_absolute()) rd.fail(n, "'plant.mjcf' must be relative to the spec's folder, not absolute");
  for (const auto& part : relative)
    if (part == "..") rd.fail(n, "'plant.mjcf' must not leave the spec's folder ('..')");
}

}  // namespace

std::string resolve_plant_mjcf(const PlantBlock& b, const std::string& spec_file) {
  std::string problem;
  std::string resolved = resolve_mjcf_path(spec_file, b.mjcf, problem);
  if (!problem.empty()) throw SpecError(b.mjcf_where, problem);  // SpecError escapes control characters
  return resolved;
}

std::string mjcf_name_problem(const std::string& name) {
  if (name.empty()) return "it is empty";
  if (name.size() > 64) return "it is longer than 64 characters";
  if (!std::isalpha(static_cast<unsigned char>(name[0])) && name[0] != '_') return "a name starts with a letter or '_'";
  for (const char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return "a name has only letters, digits and '_'";
  return {};
}

PlantBlock read_plant_block(const YamlReader& rd, const YAML::Node& n, const std::vector<std::string>& coordinates,
                            const std::vector<std::string>& inputs, int agents) {
  if (!n.IsMap()) rd.fail(n, "'plant' must be a mapping (mjcf:, joints:, actuators:, ...)");
  rd.check_keys(n, {"mjcf", "joints", "actuators", "friction", "slip_geoms", "slip_threshold"}, "'plant'");
  PlantBlock b;
  b.where = rd.at(n);
  if (!n["mjcf"]) rd.fail(n, "missing required key 'plant.mjcf' (the MuJoCo model, relative to the spec's folder)");
  b.mjcf = rd.scalar_text(n["mjcf"], "plant.mjcf");
  b.mjcf_where = rd.at(n["mjcf"]);
  check_mjcf_text(rd, n["mjcf"], b.mjcf);

  if (!n["joints"] || !n["joints"].IsMap()) rd.fail(n, "'plant.joints' must map each coordinate to a MuJoCo joint");
  std::set<std::string> used;
  for (const auto& item : n["joints"]) {
    PlantJoint j;
    j.coordinate = rd.scalar_text(item.first, "plant.joints key");
    j.where = rd.at(item.first);
    const std::string what = "plant.joints." + escape_control(elide_middle(j.coordinate, 80));
    if (!declared(j.coordinate, coordinates, agents))
      rd.fail(item.first, "'" + what + "': no coordinate of that name in the spec");
    if (item.second.IsMap()) {
      rd.check_keys(item.second, {"joint", "scale", "offset"}, "'" + what + "'");
      if (!item.second["joint"]) rd.fail(item.second, "missing required key '" + what + ".joint'");
      j.joint = mjcf_name(rd, item.second["joint"], what + ".joint");
      if (item.second["scale"]) {
        j.scale = rd.number(item.second["scale"], what + ".scale");
        if (j.scale == 0) rd.fail(item.second["scale"], "'" + what + ".scale' must not be zero");
      }
      if (item.second["offset"]) j.offset = rd.number(item.second["offset"], what + ".offset");
    } else {
      j.joint = mjcf_name(rd, item.second, what);
    }
    if (!used.insert(j.joint).second) rd.fail(item.second, "MuJoCo joint '" + j.joint + "' is mapped twice");
    b.joints.push_back(j);
  }
  if (agents == 0 && b.joints.size() != coordinates.size())
    rd.fail(n["joints"], "'plant.joints' maps " + std::to_string(b.joints.size()) + " of the spec's " +
                             std::to_string(coordinates.size()) + " coordinates; each needs its joint");

  if (!n["actuators"] || !n["actuators"].IsMap())
    rd.fail(n, "'plant.actuators' must map each input to a MuJoCo actuator");
  used.clear();
  for (const auto& item : n["actuators"]) {
    PlantActuator a;
    a.input = rd.scalar_text(item.first, "plant.actuators key");
    a.where = rd.at(item.first);
    const std::string what = "plant.actuators." + escape_control(elide_middle(a.input, 80));
    if (!declared(a.input, inputs, agents)) rd.fail(item.first, "'" + what + "': no input of that name in the spec");
    a.actuator = mjcf_name(rd, item.second, what);
    if (!used.insert(a.actuator).second) rd.fail(item.second, "MuJoCo actuator '" + a.actuator + "' is mapped twice");
    b.actuators.push_back(a);
  }
  if (agents == 0 && b.actuators.size() != inputs.size())
    rd.fail(n["actuators"], "'plant.actuators' maps " + std::to_string(b.actuators.size()) + " of the spec's " +
                                std::to_string(inputs.size()) + " inputs; each needs its actuator");

  if (n["friction"]) {
    b.friction = rd.number(n["friction"], "plant.friction");
    if (!(*b.friction > 0 && *b.friction <= 10))
      rd.fail(n["friction"], "'plant.friction' is a sliding friction coefficient in (0, 10]");
  }
  if (n["slip_geoms"]) {
    if (!n["slip_geoms"].IsSequence())
      rd.fail(n["slip_geoms"], "'plant.slip_geoms' must be a list of MuJoCo geom names");
    for (const auto& g : n["slip_geoms"]) {
      b.slip_geoms.push_back(mjcf_name(rd, g, "plant.slip_geoms"));
      b.slip_where.push_back(rd.at(g));
    }
  }
  if (n["slip_threshold"]) {
    b.slip_threshold = rd.number(n["slip_threshold"], "plant.slip_threshold");
    if (!(b.slip_threshold > 0)) rd.fail(n["slip_threshold"], "'plant.slip_threshold' must be positive [m/s]");
  }
  return b;
}

}  // namespace pcdgen
