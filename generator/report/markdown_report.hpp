#pragma once
// The human-readable analysis report (Markdown), printed by `pcdgen analyze`.
#include <string>

#include "analysis/controllability.hpp"
#include "analysis/decomposition.hpp"
#include "analysis/excitation.hpp"
#include "model/model.hpp"

namespace pcdgen {

std::string analysis_markdown(const Model& model, const Decomposition& d, const std::string& spec_hash);
std::string controllability_markdown(const Model& model, const Decomposition& d, const Controllability& c,
                                     const Excitation& e);

}  // namespace pcdgen
