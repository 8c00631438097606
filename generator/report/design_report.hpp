#pragma once
// The report of `pcdgen design` (Markdown and JSON, documented in docs/report-format.md) and
// the spec fragment that writes a design back into a spec.
#include <nlohmann/json.hpp>
#include <string>

#include "design/design.hpp"
#include "model/model.hpp"

namespace pcdgen {

std::string design_markdown(const Model& model, const Design& design);
nlohmann::json design_json(const Model& model, const Design& design);
// YAML to merge into the spec: control.pbsc.switching and the varied control.gains.
std::string design_fragment(const Model& model, const Design& design);
// The whole spec (its text `spec_text`) with the design put in: control.pbsc.switching replaced,
// the varied gains set. Re-emitted by yaml-cpp, so the original's comments and layout are lost.
std::string designed_spec(const std::string& spec_text, const Model& model, const Design& design);

}  // namespace pcdgen
