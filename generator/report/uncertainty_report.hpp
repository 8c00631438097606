#pragma once
// The report's `uncertainty` section (docs/report-format.md): the parameters the spec marks
// uncertain, their bounds, and whether Sec. IV-D's adaptive PBVC and robust PBSC apply (with the
// reason), with ∂Qsr/∂θ where they do.
#include <nlohmann/json.hpp>

#include <string>

#include "analysis/parameter_uncertainty.hpp"
#include "model/model.hpp"

namespace pcdgen {

nlohmann::json uncertainty_json(const Model& model, const UncertaintyStructure& u);
// Empty when no parameter is marked uncertain.
std::string uncertainty_markdown(const Model& model, const UncertaintyStructure& u);

}  // namespace pcdgen
