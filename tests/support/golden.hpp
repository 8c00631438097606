#pragma once
// Golden files: rendered outputs (path -> text) compared byte for byte with the expectations
// committed in a directory of the source tree. With PCDGEN_UPDATE_GOLDEN=1 in the environment
// the directory is rewritten instead (files no longer rendered are removed), so an intended
// change of the output is one command and a reviewable diff (docs/testing.md, "Golden files").
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace pcdgen::test {

using RenderedFiles = std::map<std::string, std::string>;  // path relative to the golden directory -> text

inline bool updating_golden() {
  const char* v = std::getenv("PCDGEN_UPDATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
}

inline std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every regular file under `dir`, relative to it.
inline std::set<std::string> files_under(const std::filesystem::path& dir) {
  std::set<std::string> names;
  if (!std::filesystem::is_directory(dir)) return names;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) names.insert(std::filesystem::relative(entry.path(), dir).generic_string());
  return names;
}

// "line N: expected `…` but got `…`" for the first line where the two texts part.
inline std::string first_differing_line(const std::string& expected, const std::string& actual) {
  std::istringstream e(expected), a(actual);
  std::string le, la;
  for (std::size_t line = 1;; ++line) {
    const bool more_e = static_cast<bool>(std::getline(e, le));
    const bool more_a = static_cast<bool>(std::getline(a, la));
    if (!more_e && !more_a) break;
    if (!more_e) return "line " + std::to_string(line) + ": expected end of file but got `" + la + "`";
    if (!more_a) return "line " + std::to_string(line) + ": expected `" + le + "` but got end of file";
    if (le != la) return "line " + std::to_string(line) + ":\n  expected `" + le + "`\n  but got  `" + la + "`";
  }
  return "the texts differ only in a final newline";
}

inline void write_golden(const RenderedFiles& files, const std::filesystem::path& dir) {
  for (const std::string& stale : files_under(dir))
    if (!files.count(stale)) std::filesystem::remove(dir / stale);
  for (const auto& [name, text] : files) {
    std::filesystem::create_directories((dir / name).parent_path());
    std::ofstream(dir / name, std::ios::binary) << text;
  }
}

// Compares `files` with the golden directory `dir` (or rewrites it, see above).
inline void expect_matches_golden(const RenderedFiles& files, const std::filesystem::path& dir) {
  if (updating_golden()) {
    write_golden(files, dir);
    std::cout << "PCDGEN_UPDATE_GOLDEN=1: rewrote " << dir.string() << " (" << files.size()
              << " files); review the diff before committing it\n";
    return;
  }
  const std::string hint =
      "\n(if the change of output is intended: PCDGEN_UPDATE_GOLDEN=1, or `make update-golden`, "
      "then review and commit the diff; docs/testing.md)";
  const std::set<std::string> committed = files_under(dir);
  for (const auto& [name, text] : files) {
    if (!committed.count(name)) {
      ADD_FAILURE() << (dir / name).string() << ": rendered but not committed" << hint;
      continue;
    }
    const std::string expected = read_whole_file(dir / name);
    if (expected != text)
      ADD_FAILURE() << (dir / name).string() << " differs from the rendered text at "
                    << first_differing_line(expected, text) << hint;
  }
  for (const std::string& name : committed)
    if (!files.count(name)) ADD_FAILURE() << (dir / name).string() << ": committed but no longer rendered" << hint;
}

}  // namespace pcdgen::test
