#include <iostream>

#include "cli/commands.hpp"
#include "cli/pipeline.hpp"

namespace pcdgen::cli {

namespace {
struct GenerateOptions {
  std::string spec, out;
  bool allow_geometric_phase = false, quiet = false;
};
}  // namespace

std::function<int()> add_generate(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* cmd = app.add_subcommand("generate", "Emit the allocation-free C++ dynamics and controllers of a system");
  cmd->add_option("spec", o->spec, "spec file (YAML)")->required();
  cmd->add_option("-o,--out", o->out, "output directory (files go to DIR/<system>/)")->required();
  cmd->add_flag("--allow-geometric-phase", o->allow_geometric_phase,
                "generate even when β ≠ 0 (Theorems 2 and 3 then do not apply)");
  cmd->add_flag("-q,--quiet", o->quiet, "print nothing on success");
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    const Generated g = generate_system(o->spec, o->allow_geometric_phase);
    write_emitted_files(g.files, o->out);
    if (!o->quiet)
      for (const auto& [path, content] : g.files) std::cout << o->out << "/" << path << "\n";
    return 0;
  };
}

}  // namespace pcdgen::cli
