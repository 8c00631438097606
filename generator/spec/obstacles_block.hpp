#pragma once
// The spec's optional `control.obstacles` block (docs/obstacles.md): discs and convex polygons in
// the plane of two shape coordinates, each robot a disc of a given radius, the least distance
// between two robots of a formation, and the workspace box the critical points are searched in.
// Numbers only: the block is data, never pasted into an expression or into C++.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "spec/diagnostic.hpp"

namespace YAML {
class Node;
}

namespace pcdgen {

class YamlReader;

struct ObstacleDisc {
  std::array<double, 2> center{};
  double radius = 0;
  SourceLocation where;
};

// Vertices in order (either orientation), strictly convex: checked when read.
struct ObstaclePolygon {
  std::vector<std::array<double, 2>> vertices;
  SourceLocation where;
};

struct ObstaclesSpec {
  std::array<std::string, 2> position;  // the plane's coordinates, e.g. x, y (per agent in a formation)
  SourceLocation position_where;
  std::vector<ObstacleDisc> discs;
  std::vector<ObstaclePolygon> polygons;
  double robot_radius = 0;           // each robot's body: a disc about its position
  std::optional<double> separation;  // least centre-to-centre distance of two robots (default 2·radius)
  SourceLocation separation_where;
  double gain = 1;                                   // k_o of the barrier factor
  double sharpness = 20;                             // p of the polygons' smooth maximum [1/m]
  std::array<std::array<double, 2>, 2> workspace{};  // [[x_min, x_max], [y_min, y_max]]
  SourceLocation workspace_where;
  SourceLocation where;
};

// `control.obstacles:`; throws SpecError at the offending token.
ObstaclesSpec read_obstacles_block(const YamlReader& yaml, const YAML::Node& node);

}  // namespace pcdgen
