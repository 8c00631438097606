#pragma once
// Output files appear whole or not at all (docs/cli.md, "Output files"). Every target is
// resolved and checked first (io/output_target.hpp): nothing is touched when any is refused.
// Regular files are written to anonymous temporaries (O_TMPFILE; unguessable named ones where
// the file system lacks it) in the final file's directory, synced, and renamed over it only when
// every temporary is complete; a symbolic link is followed and kept; character devices and FIFOs
// are written in place and never replaced. On every failure the temporaries are removed.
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

// All or nothing for a set of files (path, content): all are checked, then every temporary is
// written, then devices and FIFOs are written, then the temporaries are renamed into place.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files);

// The checks alone, for a command to refuse its outputs before long work (throws OutputError).
// An output that is one of the `inputs` (the spec, under any spelling or link) is refused too:
// a report written over its own spec would destroy it.
// With `create_directories`, a missing directory on the way is fine (made when the files are
// written, io/output_directories.hpp) as long as no ancestor is something else than a directory.
void check_output_files(const std::vector<std::string>& paths, const std::vector<std::string>& inputs = {},
                        bool create_directories = false);

}  // namespace pcdgen
