#pragma once
// The spec's obstacles as C++ tables of the runtime's clearance geometry (pcdgen/clearance.hpp):
// the generated Model's `obstacles` (templates/system.hpp.mustache), which the PBSC's switch
// rule reads, and the simulator main's (templates/simulate_main.cpp.mustache) for the Monte
// Carlo's clearance. Indices and numbers are printed here from the validated model (shortest
// round trip), never text of the spec.
#include <set>
#include <string>

#include "emit/template_renderer.hpp"
#include "model/obstacles.hpp"

namespace pcdgen {

// The data of an `obstacles` section: position, robots, discs (x, y, radius), polygons (index,
// vertices, count), has_discs / has_polygons, discs_table / polygons_table (the simulator main's
// names or nullptr), disc_count, polygon_count, robot_radius, separation.
kainjow::mustache::data obstacle_tables(const ObstacleSetup& o);
// The tags of that section.
const std::set<std::string>& obstacle_table_tags();

}  // namespace pcdgen
