#include <fmt/format.h>

#include <iostream>
#include <optional>

#include "analysis/front_half.hpp"
#include "cli/analysis_reports.hpp"
#include "cli/budget_options.hpp"
#include "cli/commands.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_options.hpp"
#include "io/atomic_file.hpp"
#include "io/output_directories.hpp"

namespace pcdgen::cli {

namespace {
struct AnalyzeOptions {
  std::string spec, json, markdown;
  bool normalize = false, quiet = false, no_design = false, force_design = false;
  int samples = 8;
  double singular_timeout = 120;
};
}  // namespace

std::function<int()> add_analyze(CLI::App& app) {
  auto options = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd =
      app.add_subcommand("analyze", "Derive the passive configuration decomposition and prove its conditions");
  cmd->add_option("spec", options->spec, "spec file (YAML)")->required();
  add_budget_options(cmd, &options->spec, "analysis");
  cmd->add_option("--json", options->json, "write the JSON report to FILE")->check(output_file());
  cmd->add_option("--markdown", options->markdown, "write the Markdown report to FILE (default: standard output)")
      ->check(output_file());
  cmd->add_flag("--normalize", options->normalize, "orthonormalise Ds (DsᵀDs = I, as the paper assumes)");
  cmd->add_option("--samples", options->samples, "numeric sample points per check")->check(CLI::Range(1, 1000));
  cmd->add_option("--singular-timeout", options->singular_timeout,
                  "seconds Singular may take for the singular sets (each of its at most two runs); sets not "
                  "finished are reported 'not computed'")
      ->check(number_check({1, false, 86400}));
  cmd->add_flag("-q,--quiet", options->quiet, "do not print the report");
  cmd->add_flag("--no-design", options->no_design,
                "leave out the suggested design (run by default when the spec has a PBSC switching set or a "
                "design block and at most 24 coordinates)");
  cmd->add_flag("--design", options->force_design, "include the suggested design whatever the system's size");
  return [cmd, options]() -> int {
    if (!cmd->parsed()) return -1;
    std::vector<std::string> outputs;
    if (!options->json.empty()) outputs.push_back(options->json);
    if (!options->markdown.empty()) outputs.push_back(options->markdown);
    check_output_files(outputs, {options->spec}, true);  // refuse them before the analysis, not after it
    const ZeroSetOptions zero_sets{options->singular_timeout};
    DecompositionOptions decomposition;
    decomposition.normalize = options->normalize;
    decomposition.samples = options->samples;
    decomposition.zero_sets = zero_sets;
    // The control terms only for the design (analysis_reports): the analysis reports systems without controllers.
    const FrontHalf front = front_half(options->spec, FrontHalfOptions::analysis(decomposition));
    const Spec& spec = front.spec;
    const Model& model = front.model;
    const Decomposition& d = front.decomposition;
    // Render everything before writing anything, so a failure leaves no partial output.
    AnalysisReportOptions report_options;
    report_options.zero_sets = zero_sets;
    report_options.no_design = options->no_design;
    report_options.force_design = options->force_design;
    report_options.json = !options->json.empty();
    const AnalysisReports reports = analysis_reports(spec, model, d, report_options);
    const std::string& markdown = reports.markdown;
    const std::string json = options->json.empty() ? std::string() : reports.json.dump(2) + "\n";
    std::vector<std::pair<std::string, std::string>> files;
    if (!options->json.empty()) files.emplace_back(options->json, json);
    if (!options->markdown.empty()) files.emplace_back(options->markdown, markdown);
    write_files_making_directories(files);
    // Standard output carries one document: the Markdown only when no report was sent there.
    if (options->markdown.empty() && !options->quiet && !writes_to_stdout({options->json})) print_to_stdout(markdown);
    return 0;
  };
}

}  // namespace pcdgen::cli
