#pragma once
// The two reports of `pcdgen analyze SPEC --json J --markdown M`, rendered in-process the way
// cli/analyze_command.cpp renders them (default options): the report stage's tests compare them
// with golden files and with docs/report-format.md.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "analysis/control_terms.hpp"
#include "analysis/controllability.hpp"
#include "analysis/decomposition.hpp"
#include "analysis/excitation.hpp"
#include "design/design.hpp"
#include "model/build_model.hpp"
#include "report/design_report.hpp"
#include "report/json_report.hpp"
#include "report/markdown_report.hpp"
#include "report/uncertainty_report.hpp"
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
  const ZeroSetOptions zero_sets{};
  const Decomposition d = decompose(model, DecompositionOptions{});
  const Controllability controllability = analyse_controllability(model, d, zero_sets);
  const Excitation excitation = analyse_excitation(model, d);
  std::optional<Design> design;
  std::string design_skipped;
  if ((!model.control.pbsc_switching.empty() || s.design.present) && model.n() <= 24) {
    try {
      design = design_system(model, d, derive_control_terms(model, d), DesignOptions{});
    } catch (const SpecErrors& e) {
      design_skipped = e.errors().front().what();
    }
  }
  Reports r;
  const UncertaintyStructure uncertainty = analyse_uncertainty(model, d);
  r.markdown = analysis_markdown(model, d, s.content_hash) +
               controllability_markdown(model, d, controllability, excitation) +
               uncertainty_markdown(model, uncertainty);
  if (design) r.markdown += design_markdown(model, *design);
  if (!design_skipped.empty()) r.markdown += "## Suggested design\n\nNot designed: " + design_skipped + "\n";
  r.json = analysis_json(model, d, s.content_hash);
  r.json["controllability"] = controllability_json(controllability, excitation, d.beta_zero);
  r.json["uncertainty"] = uncertainty_json(model, uncertainty);
  if (design) r.json["controllability"]["design"] = design_json(model, *design);
  if (!design_skipped.empty()) r.json["controllability"]["design"] = {{"evaluated", false}, {"reason", design_skipped}};
  r.json_text = r.json.dump(2) + "\n";
  return r;
}

}  // namespace pcdgen::test
