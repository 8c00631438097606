#pragma once
// The spec's optional `plant:` block: a MuJoCo model (MJCF) that `pcdgen simulate --plant mujoco`
// drives instead of pcdgen's own plant, and how the spec's coordinates and inputs map to its
// joints and actuators (docs/physics.md, docs/spec-format.md). Only its shape and its strings are
// checked here; the file itself when the plant is used (resolve_plant_mjcf), and whether it has
// the named joints and actuators when MuJoCo loads it, reported at these locations.
#include <optional>
#include <string>
#include <vector>

#include "spec/diagnostic.hpp"

namespace YAML {
class Node;
}

namespace pcdgen {

class YamlReader;

// One spec coordinate read from one MuJoCo joint: q = scale · qpos + offset, q̇ = scale · qvel.
struct PlantJoint {
  std::string coordinate, joint;
  double scale = 1, offset = 0;
  SourceLocation where;
};

// One spec input written to one MuJoCo actuator (ctrl = u / gear).
struct PlantActuator {
  std::string input, actuator;
  SourceLocation where;
};

struct PlantBlock {
  std::string mjcf;  // as written, relative to the spec's folder
  SourceLocation mjcf_where;
  std::vector<PlantJoint> joints;
  std::vector<PlantActuator> actuators;
  std::optional<double> friction;       // the sliding friction of every geom that has friction
  std::vector<std::string> slip_geoms;  // geoms whose contacts' point velocity is the slip
  std::vector<SourceLocation> slip_where;
  double slip_threshold = 0.01;  // [m/s] a sample slips when a contact point moves faster
  SourceLocation where;
};

// The largest MJCF file accepted, in bytes (runtime/pcdgen/mjcf_path.hpp's rule).
inline constexpr long plant_mjcf_size_limit = 4L << 20;

// Reads `plant:` of a spec whose coordinates and inputs are given (for a multi-agent spec: the
// per-agent names, with `agents` the count, so x2 names agent 2's x). Throws SpecError at the
// offending node.
PlantBlock read_plant_block(const YamlReader& rd, const YAML::Node& n, const std::vector<std::string>& coordinates,
                            const std::vector<std::string>& inputs, int agents);

// The MJCF's path, absolute and without symbolic links, checked to be a regular file of at most
// plant_mjcf_size_limit bytes inside the spec's folder. Done when the plant is used, not when the
// spec is read, so that a copy of a spec without its MJCF still analyses and simulates on the
// built-in plant. Throws SpecError at plant.mjcf.
std::string resolve_plant_mjcf(const PlantBlock& b, const std::string& spec_file);

// "" or why `name` is not accepted as an MJCF name: [A-Za-z_][A-Za-z0-9_]*, at most 64 characters.
std::string mjcf_name_problem(const std::string& name);

}  // namespace pcdgen
