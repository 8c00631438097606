#include "io/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "io/budget.hpp"

namespace pcdgen {

namespace {

std::string temporary_for(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

void write_temporary(const std::string& path, const std::string& content) {
  const std::filesystem::path target(path);
  if (target.has_parent_path() && !std::filesystem::is_directory(target.parent_path()))
    throw OutputError(path + ": error: directory " + target.parent_path().string() + " does not exist");
  const std::string temporary = temporary_for(path);
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) throw OutputError(path + ": error: cannot write here");
  out << content;
  out.flush();
  if (!out) {
    std::remove(temporary.c_str());
    throw OutputError(path + ": error: writing failed");
  }
}

}  // namespace

void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  const budget::WriteGuard guard;  // the time-budget watchdog never stops the process mid-set
  std::size_t written = 0;
  try {
    for (; written < files.size(); ++written) write_temporary(files[written].first, files[written].second);
  } catch (...) {
    for (std::size_t i = 0; i < written; ++i) std::remove(temporary_for(files[i].first).c_str());
    throw;
  }
  for (const auto& [path, content] : files) {
    std::error_code ec;
    std::filesystem::rename(temporary_for(path), path, ec);
    if (ec) {
      for (const auto& f : files) std::remove(temporary_for(f.first).c_str());
      throw OutputError(path + ": error: cannot rename into place: " + ec.message());
    }
  }
}

void write_file_atomically(const std::string& path, const std::string& content) {
  write_files_atomically({{path, content}});
}

}  // namespace pcdgen
