// pcdgen: spec files in; decomposition, proofs, code and controllers out.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.hpp"
#include "io/atomic_file.hpp"
#include "io/budget.hpp"
#include "spec/diagnostic.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "pcdgen: passive configuration decomposition and passivity-based control of nonholonomic systems "
      "(Lee & Lui, IEEE T-RO 2017)"};
  app.set_version_flag("--version", std::string("pcdgen ") + PCDGEN_VERSION);
  app.require_subcommand(1);
  std::vector<std::function<int()>> commands = {pcdgen::cli::add_analyze(app),     pcdgen::cli::add_generate(app),
                                                pcdgen::cli::add_simulate(app),    pcdgen::cli::add_design(app),
                                                pcdgen::cli::add_robustness(app),  pcdgen::cli::add_tune(app),
                                                pcdgen::cli::add_import_urdf(app), pcdgen::cli::add_clearance(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  using pcdgen::budget::settle;  // first in every exit path: the time-budget watchdog ends the race
  try {
    for (const auto& run : commands) {
      const int code = run();
      if (code >= 0) return settle(), code;
    }
    return settle(), 2;
  } catch (const pcdgen::SpecErrors& e) {
    settle();
    for (const auto& error : e.errors()) std::cerr << error.what() << "\n";
    return 1;
  } catch (const pcdgen::SpecError& e) {
    settle();
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const pcdgen::OutputError& e) {
    settle();
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {  // beyond --memory-limit (RLIMIT_AS): the input asked too much
    settle();
    std::cerr << pcdgen::budget::memory_exceeded_message() << "\n";
    return 1;
  } catch (const std::exception& e) {
    settle();
    std::cerr << "pcdgen: error: internal error during " << pcdgen::budget::current_phase() << ": " << e.what() << "\n";
    return 3;
  }
}
