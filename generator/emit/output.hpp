#pragma once
// Where emitted files go: an abstract sink, so tests capture files in memory and the CLI writes
// them to disk only after every file has been rendered (no partial output on failure).
#include <map>
#include <string>

namespace pcdgen {

using EmittedFiles = std::map<std::string, std::string>;  // relative path -> content

// Writes every file under `directory` (created if needed) all or nothing (io/atomic_file.hpp);
// directories made for them are removed again when the files cannot be written.
void write_emitted_files(const EmittedFiles& files, const std::string& directory);

}  // namespace pcdgen
