#pragma once
// Output files appear whole or not at all: written to temporaries beside the targets, then
// renamed. A failed run leaves no partial output behind.
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pcdgen {

// An output file could not be written; what() is "path: error: reason".
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void write_file_atomically(const std::string& path, const std::string& content);

// All or nothing for a set of files: every temporary is written before any is renamed.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace pcdgen
