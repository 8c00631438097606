#pragma once
// Small text helpers every stage uses, kept once: a whole file read into memory, a list joined
// with a separator, and a word quoted for a POSIX shell.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pcdgen {

// The bytes of the file at `path` (binary: nothing translated), or nullopt if it cannot be
// opened. Callers say what the file was in their own error. Unbounded: spec files, which a user
// can point at /dev/zero, are read by spec_reader under the spec-size limit instead.
std::optional<std::string> read_file(const std::string& path);

// "a, b, c" (or with another separator); empty for no items.
std::string joined(const std::vector<std::string>& items, std::string_view separator = ", ");

// `word` as one single-quoted shell word: 'it'\''s' for it's. Only tests and scripts build shell
// command lines; pcdgen itself starts processes from argument vectors (io/subprocess).
std::string shell_quote(const std::string& word);

}  // namespace pcdgen
