#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "analysis/front_half.hpp"
#include "cli/budget_options.hpp"
#include "cli/commands.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_options.hpp"
#include "design/design.hpp"
#include "io/atomic_file.hpp"
#include "io/output_directories.hpp"
#include "report/design_report.hpp"
#include "spec/diagnostic.hpp"

namespace pcdgen::cli {

namespace {
struct DesignCommandOptions {
  std::string spec, json, markdown, fragment, write_spec;
  DesignOptions design;
  bool quiet = false, no_profile = false, no_separation = false;
};
}  // namespace

std::function<int()> add_design(CLI::App& app) {
  auto o = std::make_shared<DesignCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design", "Choose PBSC switching configurations and PBVC profile gains by D-optimal design (Theorem 4, Ipopt)");
  cmd->add_option("spec", o->spec, "spec file (YAML)")->required();
  add_budget_options(cmd, &o->spec, "design");
  cmd->add_option("--points", o->design.points,
                  "switching configurations to place (default: design.points, or as "
                  "many as the spec's switching set)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--starts", o->design.starts, "Ipopt starting points per problem")->check(CLI::Range(1, 200));
  cmd->add_option("--window", o->design.window, "profile Gramian window [s] (default: design.window or t_final)")
      ->check(number_check(positive_number));
  cmd->add_option("--delta-o", o->design.delta_o, "Theorem 3's level δo (default: control.pbsc.stop.phi)")
      ->check(number_check(positive_number));
  cmd->add_flag("--no-profile", o->no_profile, "do not design the profile gains");
  cmd->add_flag("--no-separation", o->no_separation, "do not compute the separation distance D");
  cmd->add_option("--fragment", o->fragment, "write the design as a YAML spec fragment to FILE")->check(output_file());
  cmd->add_option("--write-spec", o->write_spec,
                  "write a copy of the spec with the design put in (comments are not kept) to FILE")
      ->check(output_file());
  cmd->add_option("--json", o->json, "write the design report as JSON to FILE")->check(output_file());
  cmd->add_option("--markdown", o->markdown, "write the design report as Markdown to FILE (default: standard output)")
      ->check(output_file());
  cmd->add_flag("--verbose-ipopt", o->design.nlp.verbose, "show Ipopt's iteration log");
  cmd->add_option("--max-iterations", o->design.nlp.max_iterations, "Ipopt's iteration limit per run (default 500)")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("-q,--quiet", o->quiet, "do not print the report");
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    o->design.profile = !o->no_profile;
    o->design.separation = !o->no_separation;
    std::vector<std::string> outputs;
    for (const std::string* path : {&o->json, &o->markdown, &o->fragment, &o->write_spec})
      if (!path->empty()) outputs.push_back(*path);
    check_output_files(outputs, {o->spec}, true);  // refuse them before the design, not after it
    const FrontHalf front = front_half(o->spec);
    const Model& model = front.model;
    const Decomposition& d = front.decomposition;
    const ControlTerms& terms = front.control;
    if (!model.control.present || model.control.phi_s.is_zero())
      throw SpecError(model.control.present ? model.control.where : SourceLocation{model.file, 1, 1},
                      "design needs a control block with a navigation potential (control.potential)");
    const Design design = design_system(model, d, terms, o->design);
    // A design problem that could not be posed is a spec problem; one Ipopt could not solve is not.
    auto unsolved = [](const SolverSummary& s) { return s.starts > 0 && s.converged == 0; };
    if (!design.switching.evaluated && !design.profile.evaluated) {
      const bool solver = unsolved(design.switching.solver) || unsolved(design.profile.solver);
      std::cerr << fmt::format("{}: error: no design: {}{}\n", model.file, design.switching.reason,
                               model.design.vary.empty() ? "" : "; profile: " + design.profile.reason);
      return solver ? 4 : 1;
    }
    const std::string markdown = design_markdown(model, design);
    std::vector<std::pair<std::string, std::string>> files;
    if (!o->json.empty()) files.emplace_back(o->json, design_json(model, design).dump(2) + "\n");
    if (!o->markdown.empty()) files.emplace_back(o->markdown, markdown);
    if (!o->fragment.empty()) files.emplace_back(o->fragment, design_fragment(model, design));
    if (!o->write_spec.empty()) {
      files.emplace_back(o->write_spec, designed_spec(front.spec.source, model, design));  // the bytes that were read
    }
    write_files_making_directories(files);
    if (o->markdown.empty() && !o->quiet && !writes_to_stdout({o->json, o->fragment, o->write_spec}))
      print_to_stdout(markdown);
    return 0;
  };
}

}  // namespace pcdgen::cli
