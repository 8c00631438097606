#include <iostream>

#include "cli/budget_options.hpp"
#include "cli/commands.hpp"
#include "cli/mujoco_plant_source.hpp"
#include "cli/output_options.hpp"
#include "cli/pipeline.hpp"
#include "spec/diagnostic.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen::cli {

namespace {
struct GenerateOptions {
  std::string spec, out, expect_system;
  bool allow_geometric_phase = false, quiet = false, allow_degenerate_basis = false, mujoco_plant = false;
  EmitChoices choices;
};
}  // namespace

std::function<int()> add_generate(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* cmd = app.add_subcommand("generate", "Emit the allocation-free C++ dynamics and controllers of a system");
  cmd->add_option("spec", o->spec, "spec file (YAML)")->required();
  add_budget_options(cmd, &o->spec, "generation");
  cmd->add_option("-o,--out", o->out, "output directory (files go to DIR/<system>/)")
      ->required()
      ->check(output_directory());
  cmd->add_flag("--allow-geometric-phase", o->allow_geometric_phase,
                "generate even when β ≠ 0 (Theorems 2 and 3 then do not apply)");
  cmd->add_flag("--allow-degenerate-basis", o->allow_degenerate_basis,
                "generate even when Ds is not proved a basis wherever As has full row rank on the bounds");
  cmd->add_option("--expect-system", o->expect_system,
                  "fail unless the spec's system name is this (build integration)");
  cmd->add_flag("--factorised-allocation", o->choices.factorised_allocation,
                "solve the allocation SᵀB u = rhs by LU/SVD at run time even where SᵀB splits into small "
                "blocks that are inverted at generation");
  cmd->add_flag("--solved-dynamics", o->choices.solved_dynamics,
                "solve diag(Hs, Hr) v̇ = Sᵀτ − Q v at run time even where Hs and Hr are diagonal and the "
                "accelerations are generated in one body");
  cmd->add_flag("--unrolled-agents", o->choices.unrolled_agents,
                "emit a stacked system's bodies agent by agent even where they are proved to be one agent's "
                "terms run in a loop over the agents");
  cmd->add_flag("--mujoco-plant", o->mujoco_plant,
                "also write <system>/<system>_mujoco_plant.hpp, the spec's plant block for the Python module's "
                "simulate(plant=\"mujoco\") (nothing when the spec has no plant block)");
  cmd->add_flag("-q,--quiet", o->quiet, "print nothing on success");
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    const Generated g = generate_system(o->spec, o->allow_geometric_phase, o->choices, o->allow_degenerate_basis);
    if (!o->expect_system.empty() && g.model.system != o->expect_system)
      throw SpecError({o->spec, 0, 0}, "the spec's system is '" + g.model.system + "', but the build expects '" +
                                           o->expect_system + "' (pcdgen_add_system(... SYSTEM name))");
    EmittedFiles files = g.files;
    if (o->mujoco_plant)
      if (const Spec spec = read_spec_file(o->spec); spec.plant)
        files[g.model.system + "/" + g.model.system + "_mujoco_plant.hpp"] =
            mujoco_plant_header(*spec.plant, g.model.system, g.spec_hash);
    write_emitted_files(files, o->out);
    if (!o->quiet)
      for (const auto& [path, content] : files) std::cout << o->out << "/" << path << "\n";
    return 0;
  };
}

}  // namespace pcdgen::cli
