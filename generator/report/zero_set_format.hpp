#pragma once
// Singular sets (analysis/zero_set.hpp) as report text: a short cell for the Markdown tables,
// a bulleted list with the numeric evidence, and the JSON form.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "analysis/zero_set.hpp"

namespace pcdgen {

// "none", "l = 0", "block 2: theta1 = 0, theta2 = pi", "not computed (reason)".
std::string zero_sets_cell(const std::vector<ZeroSet>& sets);

// One bullet per component with its dimension, real points, bounds and numeric check.
std::string zero_sets_details(const std::string& what, const std::vector<ZeroSet>& sets);

nlohmann::json zero_sets_json(const std::vector<ZeroSet>& sets);

}  // namespace pcdgen
