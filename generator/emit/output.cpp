#include "emit/output.hpp"

#include <filesystem>

#include "io/atomic_file.hpp"

namespace pcdgen {

void write_emitted_files(const EmittedFiles& files, const std::string& directory) {
  std::vector<std::pair<std::string, std::string>> targets;
  for (const auto& [path, content] : files) {
    const std::filesystem::path target = std::filesystem::path(directory) / path;
    std::error_code ec;
    std::filesystem::create_directories(target.parent_path(), ec);
    if (ec) throw OutputError(target.parent_path().string() + ": error: cannot create directory: " + ec.message());
    targets.emplace_back(target.string(), content);
  }
  write_files_atomically(targets);
}

}  // namespace pcdgen
