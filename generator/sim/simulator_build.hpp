#pragma once
// Compiles a generated system into its simulator, with a content-addressed build cache
// (sim/simulator_cache.hpp): the cache key hashes the generated sources, the runtime headers,
// the compiler (its words and its --version) and its flags, so a second run with the same spec
// starts without compiling.
//
// The compiler is $CXX (default c++), run without a shell: the value is split at spaces and tabs
// into words, the first is the program (looked up in PATH), the rest are its first arguments, so
// `CXX="ccache g++"` and `CXX="clang++ -stdlib=libc++"` work, while quotes, `$`, backquotes,
// `;`, `|`, `>` or globs are ordinary characters of a word and never run anything. (A word
// cannot contain a space.) $CXX is the user's choice of program, trusted like PATH.
#include <memory>
#include <string>
#include <vector>

#include "emit/output.hpp"
#include "io/temporary_directory.hpp"
#include "io/unique_fd.hpp"

namespace pcdgen {

struct SimulatorBuild {
  std::string binary;   // its path, for messages and for running it by hand
  UniqueFd executable;  // the checked binary, open: run this (SubprocessOptions::executable_fd)
  bool cached = false;
  bool kept = true;  // false: no usable cache directory, built in a private directory for this run
  std::unique_ptr<TemporaryDirectory> scratch;  // that private directory (removed with this object)
};

// $CXX split into words (see above); {"c++"} if unset or blank.
std::vector<std::string> compiler_command();

// Throws std::runtime_error with the compiler's output when compilation fails, OutputError when
// the cache directory is unsafe or cannot be written, Interrupted on SIGINT/SIGTERM/SIGHUP.
// Notes (waiting for a lock, a rebuilt entry, no cache) go to standard error; with `quiet` only
// warnings do.
// `libraries` are linked after the sources (e.g. -lmujoco for the MuJoCo plant); they are part of
// the cache key.
SimulatorBuild build_simulator(const std::string& system, const EmittedFiles& files, const std::string& main_source,
                               bool quiet = false, const std::vector<std::string>& libraries = {});

}  // namespace pcdgen
