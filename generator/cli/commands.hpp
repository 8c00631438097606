#pragma once
// The subcommands of `pcdgen`. Each registers its options on the CLI11 app and returns the
// function that runs it (exit code: 0 ok, 1 bad input, 2 usage, 3 internal error, 4 no design: Ipopt did not converge).
#include <CLI/CLI.hpp>
#include <functional>

namespace pcdgen::cli {

std::function<int()> add_analyze(CLI::App& app);
std::function<int()> add_generate(CLI::App& app);
std::function<int()> add_simulate(CLI::App& app);
std::function<int()> add_design(CLI::App& app);
std::function<int()> add_robustness(CLI::App& app);  // runs python3 -m pcdgen.robustness
std::function<int()> add_tune(CLI::App& app);
std::function<int()> add_import_urdf(CLI::App& app);  // URDF → spec (generator/urdf)
std::function<int()> add_clearance(CLI::App& app);    // a run's clearance, for the Python module

}  // namespace pcdgen::cli
