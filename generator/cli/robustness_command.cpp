// `pcdgen robustness SPEC... [options]`: the Monte Carlo study of docs/robustness.md, which is
// Python on Dask (generator/python/pcdgen/robustness.py). This command finds an interpreter that
// has Dask, points PYTHONPATH at the package (the install tree, else this source tree) and PCDGEN
// at this binary, and runs `python3 -m pcdgen.robustness` with every argument as it was given (by
// argument vector: no shell), so the options, their checks, --help and the exit codes are the
// study's own.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "io/interrupt_guard.hpp"
#include "io/python_helper.hpp"
#include "io/subprocess.hpp"

namespace pcdgen::cli {

namespace {

// What the study imports; pybind11 and NumPy are pcdgen.compile's.
constexpr const char* kProbe = "import numpy, pybind11\nfrom dask import distributed\n";

}  // namespace

std::function<int()> add_robustness(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "robustness",
      "Monte Carlo study on Dask: success rate, convergence time, final error and peak inputs of each "
      "controller against parameter error (docs/robustness.md; `pcdgen robustness --help` for its options)");
  // Every argument, --help included, goes to the study's own parser, in order.
  cmd->set_help_flag();
  cmd->prefix_command();
  return [cmd]() -> int {
    if (!cmd->parsed()) return -1;
    std::string why;
    // PYTHONSAFEPATH already for the probe below (io/python_helper.hpp).
    prepare_python_environment();
    const std::string python = find_python(kProbe, why);
    if (python.empty()) {
      std::cerr << "pcdgen robustness: error: no Python with Dask (" << why
                << "): install Debian's python3-distributed, python3-numpy and python3-pybind11 "
                   "(scripts/install-deps.sh), or set PCDGEN_PYTHON to an interpreter that has them\n";
      return 3;
    }
    std::vector<std::string> argv = {python, "-m", "pcdgen.robustness"};
    for (const std::string& a : cmd->remaining()) argv.push_back(a);
    SubprocessOptions options;
    options.limits = {0, 0};  // a study runs as long as it asks (Ctrl-C stops it); Dask needs address space
    options.out = {ChildStream::inherit};
    options.err = {ChildStream::inherit};
    options.grace_seconds = 30;  // the study closes its Dask cluster and removes its files
    try {
      const InterruptGuard guard;
      const SubprocessResult r = run_process(argv, "", options);
      if (!r.started) throw std::runtime_error("cannot run " + python + ": " + r.error);
      if (r.exit_code < 0) throw std::runtime_error("the study (" + python + " -m pcdgen.robustness) " + r.error);
      return r.exit_code;
    } catch (const Interrupted& e) {
      return 128 + e.signal();
    }
  };
}

}  // namespace pcdgen::cli
