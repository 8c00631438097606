#include "emit/output.hpp"

#include <filesystem>

#include "io/atomic_file.hpp"

namespace pcdgen {

void write_emitted_files(const EmittedFiles& files, const std::string& directory) {
  for (const auto& [path, content] : files) {
    const std::filesystem::path target = std::filesystem::path(directory) / path;
    std::filesystem::create_directories(target.parent_path());
    write_file_atomically(target.string(), content);
  }
}

}  // namespace pcdgen
