#pragma once
// The clearance of a run to the spec's obstacles and between its robots (docs/obstacles.md):
// computed from the logged configurations after the run, so the generated simulator and the
// runtime stay as they are. One column per obstacle (clearance_disc1 …) and clearance_robots at
// the end of the CSV, and the least of each over the run in the summary's "clearance".
#include <nlohmann/json.hpp>

#include <string>

#include "emit/obstacle_tables.hpp"  // obstacle_tables(), which the pipeline renders the simulator main with

#include "model/obstacles.hpp"

namespace pcdgen {

// `csv` is the simulator's CSV (t, then the coordinates with s first); returns it with the
// clearance columns appended and sets summary["clearance"]. Throws std::runtime_error on a
// malformed CSV.
std::string add_clearance_columns(const ObstacleSetup& o, unsigned ns, const std::string& csv, nlohmann::json& summary);

}  // namespace pcdgen
