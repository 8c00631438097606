#include <filesystem>
#include <iostream>

#include "cli/budget_options.hpp"
#include "cli/commands.hpp"
#include "cli/output_options.hpp"
#include "io/atomic_file.hpp"
#include "io/output_directories.hpp"
#include "io/text.hpp"
#include "spec/diagnostic.hpp"
#include "spec/spec_reader.hpp"
#include "urdf/urdf_import.hpp"

namespace pcdgen::cli {

namespace {
struct ImportOptions {
  std::string urdf, wheels, casters, out, system;
  bool quiet = false;
};

std::vector<std::string> split_names(const std::string& list) {
  std::vector<std::string> names;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = list.find(',', start);
    names.push_back(list.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return names;
    start = comma + 1;
  }
}
}  // namespace

std::function<int()> add_import_urdf(CLI::App& app) {
  auto o = std::make_shared<ImportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "import-urdf", "Write the spec of a differential-drive robot from its URDF (masses, inertias, geometry)");
  cmd->add_option("urdf", o->urdf, "URDF file (plain URDF; expand a .xacro first)")->required();
  add_budget_options(cmd, &o->urdf, "URDF import");
  cmd->add_option("--wheels", o->wheels, "the wheel joints, left then right: LEFT_JOINT,RIGHT_JOINT")->required();
  cmd->add_option("--caster", o->casters, "joints of passive swivel casters (comma-separated): their mass counts");
  cmd->add_option("--system", o->system, "the spec's system name (default: the URDF robot's name)");
  cmd->add_option("-o,--out", o->out, "write the spec to FILE (- for standard output)")
      ->required()
      ->check(output_file());
  cmd->add_flag("-q,--quiet", o->quiet, "print nothing on success");
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    UrdfImportOptions options;
    const std::vector<std::string> wheels = split_names(o->wheels);
    if (wheels.size() != 2 || wheels[0].empty() || wheels[1].empty())
      throw SpecError({o->urdf, 0, 0}, "--wheels names two joints, left then right (LEFT_JOINT,RIGHT_JOINT), not '" +
                                           escape_control(elide_middle(o->wheels, 120)) + "'");
    options.left_wheel = wheels[0];
    options.right_wheel = wheels[1];
    if (!o->casters.empty()) options.casters = split_names(o->casters);
    check_output_files({o->out}, {o->urdf}, true);  // before the work, as every command does
    const std::string text = read_urdf_file(o->urdf);
    const DifferentialDrive robot = read_differential_drive(o->urdf, text, options);
    std::string system = o->system.empty() ? robot.robot : o->system;
    if (const std::string problem = name_problem(system); !problem.empty())
      throw SpecError({o->urdf, 0, 0}, "the system name '" + escape_control(elide_middle(system, 60)) + "' (" +
                                           (o->system.empty() ? "the URDF robot's name" : "--system") + "): " +
                                           problem + (o->system.empty() ? "; give one with --system NAME" : ""));
    const std::string spec =
        differential_drive_spec(robot, system, std::filesystem::path(o->urdf).filename().string(), options);
    // The written spec must read back as one: a check of the importer, before anything is written.
    (void)read_spec_text(spec, o->out);
    write_files_making_directories({{o->out, spec}});
    if (!o->quiet && !writes_to_stdout({o->out}))
      std::cerr << "pcdgen: wrote " << o->out << " (m = " << robot.m << " kg, Ic = " << robot.Ic
                << " kg m^2, d = " << robot.d << " m, c = " << robot.c << " m, rw = " << robot.rw
                << " m); replace its placeholder goal (control) with your robot's\n";
    return 0;
  };
}

}  // namespace pcdgen::cli
