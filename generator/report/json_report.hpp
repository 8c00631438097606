#pragma once
// The machine-readable analysis report (docs/report-format.md documents every key).
#include <nlohmann/json.hpp>

#include "analysis/controllability.hpp"
#include "analysis/decomposition.hpp"
#include "analysis/excitation.hpp"
#include "model/model.hpp"

namespace pcdgen {

nlohmann::json claim_json(const Claim& c);
nlohmann::json analysis_json(const Model& model, const Decomposition& d, const std::string& spec_hash);
// The "controllability" section (Lemma 3 and Chow, Sec. IV-C).
nlohmann::json controllability_json(const Controllability& c, const Excitation& e, bool beta_zero);

}  // namespace pcdgen
