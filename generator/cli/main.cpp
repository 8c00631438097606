// pcdgen: spec files in; decomposition, proofs, code and controllers out.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.hpp"
#include "io/atomic_file.hpp"
#include "model/build_model.hpp"
#include "spec/diagnostic.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "pcdgen: passive configuration decomposition and passivity-based control of nonholonomic systems "
      "(Lee & Lui, IEEE T-RO 2017)"};
  app.set_version_flag("--version", std::string("pcdgen ") + PCDGEN_VERSION);
  app.require_subcommand(1);
  std::vector<std::function<int()>> commands = {pcdgen::cli::add_analyze(app), pcdgen::cli::add_generate(app),
                                                pcdgen::cli::add_simulate(app), pcdgen::cli::add_design(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& run : commands) {
      const int code = run();
      if (code >= 0) return code;
    }
    return 2;
  } catch (const pcdgen::SpecErrors& e) {
    for (const auto& error : e.errors()) std::cerr << error.what() << "\n";
    return 1;
  } catch (const pcdgen::SpecError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const pcdgen::OutputError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "pcdgen: error: " << e.what() << "\n";
    return 3;
  }
}
