#include "emit/output.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "io/atomic_file.hpp"

namespace pcdgen {

namespace fs = std::filesystem;

namespace {

// Directories made for this run, removed again (if still empty) when the files cannot be written.
class CreatedDirectories {
 public:
  ~CreatedDirectories() {
    if (keep_) return;
    for (auto it = made_.rbegin(); it != made_.rend(); ++it) ::rmdir(it->c_str());
  }
  void make(const fs::path& directory) {
    std::vector<fs::path> missing;
    for (fs::path d = directory; !d.empty(); d = d.parent_path()) {
      struct stat st {};
      if (::stat(d.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode))
          throw OutputError(directory.string() + ": error: " +
                            (d == directory ? std::string("is not a directory") : d.string() + " is not a directory"));
        break;
      }
      if (errno == ENOENT)
        missing.push_back(d);
      else if (errno != ENOTDIR)
        throw OutputError(directory.string() + ": error: " + std::strerror(errno));
      if (d == d.parent_path()) break;
    }
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      if (::mkdir(it->c_str(), 0777) != 0 && errno != EEXIST)
        throw OutputError(it->string() + ": error: cannot create directory: " + std::strerror(errno));
      made_.push_back(*it);
    }
  }
  void keep() { keep_ = true; }

 private:
  std::vector<fs::path> made_;
  bool keep_ = false;
};

}  // namespace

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
