#include "emit/output.hpp"

#include <filesystem>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/output_directories.hpp"

namespace pcdgen {

namespace fs = std::filesystem;

void write_emitted_files(const EmittedFiles& files, const std::string& directory) {
  if (directory.empty()) throw OutputError("pcdgen: error: the output directory name is empty");
  std::vector<std::pair<std::string, std::string>> targets;
  for (const auto& [path, content] : files) {
    const fs::path relative(path);
    // The names come from the spec (the system's name): they must stay inside `directory`.
    bool inside = !relative.empty() && relative.is_relative();
    for (const auto& part : relative) inside = inside && part != ".." && part != ".";
    if (!inside) throw OutputError(path + ": error: an emitted file must stay inside the output directory");
    targets.emplace_back((fs::path(directory) / relative).string(), content);
  }
  CreatedDirectories created;
  for (const auto& [target, content] : targets) created.make(fs::path(target).parent_path());
  write_files_atomically(targets);
  created.keep();
}

}  // namespace pcdgen
