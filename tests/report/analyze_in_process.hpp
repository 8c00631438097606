#pragma once
// The two reports of `pcdgen analyze SPEC --json J --markdown M`, rendered in-process by the
// command's own cli/analysis_reports.cpp (default options): the report stage's tests compare them
// with golden files and with docs/report-format.md.
#include <nlohmann/json.hpp>

#include <string>

#include "analysis/decomposition.hpp"
#include "cli/analysis_reports.hpp"
#include "model/build_model.hpp"
#include "spec/spec_reader.hpp"
#include "support/golden.hpp"

namespace pcdgen::test {

struct Reports {
  nlohmann::json json;
  std::string json_text;  // as written to --json
  std::string markdown;   // as written to --markdown
};

// `spec` is a path relative to the source tree, and is named so in the reports (spec.file), as
// when pcdgen runs there: the reports do not depend on where the tree is checked out.
inline Reports analyze_in_process(const std::string& spec) {
  const Spec s = read_spec_text(read_whole_file(std::string(PCDGEN_SOURCE_DIR) + "/" + spec), spec);
  const Model model = build_model(s);
  const Decomposition d = decompose(model, DecompositionOptions{});
  cli::AnalysisReports reports = cli::analysis_reports(s, model, d, cli::AnalysisReportOptions{});
  Reports r;
  r.markdown = std::move(reports.markdown);
  r.json = std::move(reports.json);
  r.json_text = r.json.dump(2) + "\n";
  return r;
}

}  // namespace pcdgen::test
