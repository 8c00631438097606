#pragma once
// The spec's optional `plant:` block: a MuJoCo model (MJCF) that `pcdgen simulate --plant mujoco`
// drives instead of pcdgen's own plant, and how the spec's coordinates and inputs map to its
// joints and actuators (docs/physics.md, docs/spec-format.md). Only its shape and its strings are
// checked here; whether the MJCF has the named joints and actuators is checked when MuJoCo loads
// it, and reported at these locations.
#include <optional>
#include <string>
#include <vector>

#include "spec/diagnostic.hpp"

namespace YAML {
class Node;
}

namespace pcdgen {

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
  std::string mjcf;       // as written, relative to the spec's folder
  std::string mjcf_path;  // resolved: absolute, without symbolic links, inside the spec's folder
  std::vector<PlantJoint> joints;
  std::vector<PlantActuator> actuators;
  std::optional<double> friction;       // the sliding friction of every geom that has friction
  std::vector<std::string> slip_geoms;  // geoms whose contacts' point velocity is the slip
  std::vector<SourceLocation> slip_where;
  double slip_threshold = 0.01;  // [m/s] a sample slips when a contact point moves faster
  SourceLocation where;
};

// The largest MJCF file accepted, in bytes.
inline constexpr long plant_mjcf_size_limit = 4L << 20;

// Reads `plant:` of the spec file `spec_file`, whose coordinates and inputs are given (for a
// multi-agent spec: the per-agent names, with `agents` the count, so x2 names agent 2's x).
// Throws SpecError at the offending node.
PlantBlock read_plant_block(const YAML::Node& n, const std::string& spec_file,
                            const std::vector<std::string>& coordinates, const std::vector<std::string>& inputs,
                            int agents);

// "" or why `name` is not accepted as an MJCF name: [A-Za-z_][A-Za-z0-9_]*, at most 64 characters.
std::string mjcf_name_problem(const std::string& name);

}  // namespace pcdgen
