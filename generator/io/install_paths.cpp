#include "io/install_paths.hpp"

#include <cstdlib>
#include <filesystem>

namespace pcdgen {
namespace {

std::string executable_directory() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string locate(const char* variable, const std::string& installed_relative, const std::string& probe,
                   const std::string& source) {
  if (const char* env = std::getenv(variable)) return env;
  const std::string exe = executable_directory();
  if (!exe.empty()) {
    const auto candidate = std::filesystem::path(exe) / installed_relative;
    if (std::filesystem::exists(candidate / probe)) return std::filesystem::weakly_canonical(candidate).string();
  }
  return source;
}

}  // namespace

std::string template_directory() {
  return locate("PCDGEN_TEMPLATE_DIR", "../share/pcdgen/templates", "system.hpp.mustache", PCDGEN_SOURCE_TEMPLATES);
}

std::string runtime_directory() {
  return locate("PCDGEN_RUNTIME_DIR", "../include", "pcdgen/runtime.hpp", PCDGEN_SOURCE_RUNTIME);
}

std::string python_package_directory() {
  return locate("PCDGEN_PYTHON_DIR", "../share/pcdgen/python", "pcdgen/robustness.py", PCDGEN_SOURCE_PYTHON);
}

std::string eigen_include_directory() { return PCDGEN_EIGEN_INCLUDE; }

}  // namespace pcdgen
