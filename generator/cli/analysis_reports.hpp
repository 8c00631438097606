#pragma once
// The two reports of `pcdgen analyze`: controllability, the excitation Gramians, the suggested
// design and the uncertainty structure computed from the decomposition, then rendered to JSON and
// Markdown. One function, so the command and the golden tests render exactly the same reports.
#include <nlohmann/json.hpp>

#include <string>

#include "analysis/decomposition.hpp"
#include "analysis/zero_set.hpp"
#include "model/model.hpp"
#include "spec/spec.hpp"

namespace pcdgen::cli {

struct AnalysisReportOptions {
  ZeroSetOptions zero_sets;
  bool no_design = false;     // leave the suggested design out
  bool force_design = false;  // design whatever the system's size
  bool json = true;           // render the JSON report (a large system's takes a while)
};

struct AnalysisReports {
  nlohmann::json json;
  std::string markdown;
};

// Each stage runs under its budget phase; a design that fails is reported as not designed (the
// analysis does not fail with it), except for running out of memory, which ends the run.
AnalysisReports analysis_reports(const Spec& spec, const Model& model, const Decomposition& d,
                                 const AnalysisReportOptions& options);

}  // namespace pcdgen::cli
