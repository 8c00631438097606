#include "io/output_directories.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/atomic_file.hpp"
#include "io/output_target.hpp"

namespace pcdgen {

namespace fs = std::filesystem;

CreatedDirectories::~CreatedDirectories() {
  if (keep_) return;
  for (auto it = made_.rbegin(); it != made_.rend(); ++it) ::rmdir(it->c_str());
}

void CreatedDirectories::make(const fs::path& directory) {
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

void write_files_making_directories(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> paths;
  for (const auto& f : files) paths.push_back(f.first);
  CreatedDirectories created;
  for (const OutputTarget& t : resolve_output_targets(paths, MissingDirectories::create))
    if (t.kind == TargetKind::replace && !t.exists) created.make(t.directory);
  write_files_atomically(files);
  created.keep();
}

}  // namespace pcdgen
