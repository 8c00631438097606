#include <fmt/format.h>

#include <iostream>

#include "analysis/controllability.hpp"
#include "analysis/decomposition.hpp"
#include "analysis/excitation.hpp"
#include "cli/commands.hpp"
#include "io/atomic_file.hpp"
#include "io/content_hash.hpp"
#include "model/build_model.hpp"
#include "report/json_report.hpp"
#include "report/markdown_report.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen::cli {

namespace {
struct AnalyzeOptions {
  std::string spec, json, markdown;
  bool normalize = false, quiet = false;
  int samples = 8;
};
}  // namespace

std::function<int()> add_analyze(CLI::App& app) {
  auto options = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd =
      app.add_subcommand("analyze", "Derive the passive configuration decomposition and prove its conditions");
  cmd->add_option("spec", options->spec, "spec file (YAML)")->required();
  cmd->add_option("--json", options->json, "write the JSON report to FILE");
  cmd->add_option("--markdown", options->markdown, "write the Markdown report to FILE (default: standard output)");
  cmd->add_flag("--normalize", options->normalize, "orthonormalise Ds (DsᵀDs = I, as the paper assumes)");
  cmd->add_option("--samples", options->samples, "numeric sample points per check")->check(CLI::Range(1, 1000));
  cmd->add_flag("-q,--quiet", options->quiet, "do not print the report");
  return [cmd, options]() -> int {
    if (!cmd->parsed()) return -1;
    const Spec spec = read_spec_file(options->spec);
    const Model model = build_model(spec);
    const Decomposition d = decompose(model, {options->normalize, options->samples});
    const std::string hash = file_hash(options->spec);
    // Render everything before writing anything, so a failure leaves no partial output.
    const Controllability controllability = analyse_controllability(model, d);
    const Excitation excitation = analyse_excitation(model, d);
    const std::string markdown =
        analysis_markdown(model, d, hash) + controllability_markdown(model, d, controllability, excitation);
    std::string json;
    if (!options->json.empty()) {
      nlohmann::json report = analysis_json(model, d, hash);
      report["controllability"] = controllability_json(controllability, excitation, d.beta_zero);
      json = report.dump(2) + "\n";
    }
    std::vector<std::pair<std::string, std::string>> files;
    if (!options->json.empty()) files.emplace_back(options->json, json);
    if (!options->markdown.empty()) files.emplace_back(options->markdown, markdown);
    write_files_atomically(files);
    if (options->markdown.empty() && !options->quiet) std::cout << markdown;
    return 0;
  };
}

}  // namespace pcdgen::cli
