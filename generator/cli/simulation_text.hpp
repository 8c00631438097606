#pragma once
// The lines `pcdgen simulate` prints about a run, from its summary JSON (docs/cli.md).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pcdgen::cli {

// Which parameters realism's spread perturbed in the plant, and which the spec kept (`spread:
// false`), so that a spread of g or of a known length never passes unsaid; "" without a spread.
std::string spread_text(const nlohmann::json& summary, const std::vector<std::string>& all);

// The plot's name of a controller (`--controller` has checked it is one of the five).
std::string controller_title(const std::string& controller);

// Why a PBSC run ended without its final switch: each of Theorem 3's conditions (and the practice
// check) that its last state failed, against its threshold.
std::string pbsc_unfinished_text(const nlohmann::json& s);

// A Monte Carlo's clearance (runtime/pcdgen/simulation_json.hpp): the least over all its runs, the
// runs that touched an obstacle or a robot, and the starts drawn again; "" without obstacles.
std::string monte_carlo_clearance_text(const nlohmann::json& study);

}  // namespace pcdgen::cli
