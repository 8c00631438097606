#pragma once
// Compiles a generated system into its simulator, with a content-addressed build cache: the
// cache key hashes the generated sources, the runtime headers, the compiler and its flags, so a
// second run with the same spec starts without compiling.
#include <string>

#include "emit/output.hpp"

namespace pcdgen {

struct SimulatorBuild {
  std::string binary;
  bool cached = false;
};

// $PCDGEN_CACHE_DIR, else $XDG_CACHE_HOME/pcdgen, else $HOME/.cache/pcdgen, else /tmp/pcdgen-cache.
std::string cache_directory();

// Throws std::runtime_error with the compiler's output when compilation fails.
SimulatorBuild build_simulator(const std::string& system, const EmittedFiles& files, const std::string& main_source);

}  // namespace pcdgen
