#pragma once
// Output files appear whole or not at all: written to a temporary beside the target, then
// renamed. A failed run leaves no partial report behind.
#include <string>

namespace pcdgen {

// Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace pcdgen
