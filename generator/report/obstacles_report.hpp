#pragma once
// The report's `obstacles` section (docs/report-format.md, docs/obstacles.md): the barrier
// construction, whether ϕs ≥ 0 with its only zero at s_d is proved, and the critical points of
// ϕs in the workspace with their Hessian index.
#include <nlohmann/json.hpp>

#include <string>

#include "analysis/navigation.hpp"
#include "model/model.hpp"

namespace pcdgen {

nlohmann::json obstacles_json(const Model& model, const NavigationAnalysis& n);
// Empty when the spec has no control.obstacles.
std::string obstacles_markdown(const Model& model, const NavigationAnalysis& n);

}  // namespace pcdgen
