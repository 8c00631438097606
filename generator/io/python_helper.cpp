#include "io/python_helper.hpp"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "io/install_paths.hpp"
#include "io/subprocess.hpp"

namespace pcdgen {

namespace {

std::string self_path() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.string();
}

void prepend_path(const char* variable, const std::string& directory) {
  const char* old = std::getenv(variable);
  const std::string value = old && *old ? directory + ":" + old : directory;
  ::setenv(variable, value.c_str(), 1);
}

}  // namespace

std::string find_python(const std::string& probe, std::string& why) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("PCDGEN_PYTHON"); env && *env)
    candidates.emplace_back(env);
  else
    candidates = {"python3", "/usr/bin/python3"};
  for (const std::string& python : candidates) {
    const SubprocessResult r = run_subprocess({python, "-c", probe}, "", {120, 0});
    if (r.started && r.exit_code == 0) return python;
    why += (why.empty() ? "" : "; ") + python + ": " +
           (!r.started ? "not found" : "no Dask, NumPy or pybind11 (import failed)");
  }
  return {};
}

void prepare_python_environment() {
  ::setenv("PYTHONSAFEPATH", "1", 1);
  prepend_path("PYTHONPATH", python_package_directory());
  if (const std::string self = self_path(); !self.empty()) ::setenv("PCDGEN", self.c_str(), 1);
}

}  // namespace pcdgen
