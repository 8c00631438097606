#pragma once
// The folders an output needs, made when the files are written (as `simulate` makes --out):
// `analyze --json reports/coin.json` and `generate -o DIR` create the missing directories, and
// remove the ones they made again (if still empty) when the files cannot be written, so a failed
// run leaves nothing behind.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace pcdgen {

class CreatedDirectories {
 public:
  CreatedDirectories() = default;
  CreatedDirectories(const CreatedDirectories&) = delete;
  CreatedDirectories& operator=(const CreatedDirectories&) = delete;
  ~CreatedDirectories();
  // Makes `directory` and its missing parents (mode 0777 less the umask); throws OutputError
  // naming the ancestor that exists and is no directory.
  void make(const std::filesystem::path& directory);
  void keep() { keep_ = true; }

 private:
  std::vector<std::filesystem::path> made_;
  bool keep_ = false;
};

// write_files_atomically (io/atomic_file.hpp) after making the directories the files need
// (descriptors, devices and existing files need none; symbolic links are followed first).
void write_files_making_directories(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace pcdgen
