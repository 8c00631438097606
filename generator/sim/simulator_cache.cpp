#include "sim/simulator_cache.hpp"

#include <fcntl.h>
#include <pwd.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/content_hash.hpp"
#include "io/interrupt_guard.hpp"

namespace pcdgen {
namespace fs = std::filesystem;
namespace {

std::string environment(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

std::string home_from_password_database() {
  std::vector<char> buffer(16384);
  passwd entry{}, *found = nullptr;
  if (::getpwuid_r(::geteuid(), &entry, buffer.data(), buffer.size(), &found) != 0 || !found || !found->pw_dir)
    return "";
  return found->pw_dir;
}

// Why a directory may not hold programs pcdgen runs, or "".
std::string ownership_problem(const struct stat& st) {
  if (st.st_uid != ::geteuid())
    return fmt::format("it belongs to another user (uid {}, not {})", st.st_uid, ::geteuid());
  if (st.st_mode & (S_IWGRP | S_IWOTH))
    return fmt::format(
        "it is group- or world-writable (mode {:04o}), so other users could replace the simulators "
        "pcdgen runs from it; make it private (chmod 700) or set PCDGEN_CACHE_DIR",
        st.st_mode & 07777);
  return "";
}

[[noreturn]] void refuse(const std::string& path, const std::string& problem) {
  throw OutputError(path + ": error: unsafe simulator cache directory: " + problem);
}

std::string read_small_file(const std::string& path, bool& ok) {
  ok = false;
  UniqueFd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW));
  struct stat st {};
  if (!fd || ::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size > 4096) return "";
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  if (::read(fd.get(), text.data(), text.size()) != static_cast<ssize_t>(text.size())) return "";
  ok = true;
  return text;
}

std::string read_all(int fd) {
  std::string out;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0)
      out.append(buffer, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR)
      return out;
  }
}

std::string record_for(const std::string& bytes) {
  return fmt::format("sha256 {} {}\n", content_hash(bytes), bytes.size());
}

std::string record_path(const std::string& entry) { return entry + "/simulate.hash"; }

}  // namespace

std::optional<CacheLocation> cache_location() {
  if (const std::string d = environment("PCDGEN_CACHE_DIR"); !d.empty())
    return CacheLocation{fs::absolute(d).lexically_normal().string(), "PCDGEN_CACHE_DIR", true};
  // The XDG base-directory rules: a relative $XDG_CACHE_HOME is invalid and ignored.
  if (const std::string x = environment("XDG_CACHE_HOME"); !x.empty() && x[0] == '/')
    return CacheLocation{(fs::path(x) / "pcdgen").lexically_normal().string(), "XDG_CACHE_HOME", false};
  if (const std::string h = environment("HOME"); !h.empty() && h[0] == '/')
    return CacheLocation{(fs::path(h) / ".cache" / "pcdgen").lexically_normal().string(), "HOME", false};
  if (const std::string h = home_from_password_database(); !h.empty() && h[0] == '/')
    return CacheLocation{(fs::path(h) / ".cache" / "pcdgen").lexically_normal().string(), "the password database",
                         false};
  return std::nullopt;
}

bool ensure_private_directory(const std::string& path, bool may_fail) {
  // Missing components are made one by one with mode 0700 (less the umask's restrictions).
  fs::path partial;
  for (const auto& part : fs::path(path)) {
    partial /= part;
    if (::mkdir(partial.c_str(), 0700) != 0 && errno != EEXIST) {
      if (may_fail) return false;
      throw OutputError(path + ": error: cannot make the simulator cache directory: " + std::strerror(errno));
    }
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (may_fail) return false;
    throw OutputError(path + ": error: cannot use the simulator cache directory: " + std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode)) refuse(path, "it is not a directory");
  if (const std::string problem = ownership_problem(st); !problem.empty()) refuse(path, problem);
  return true;
}

void ensure_private_entry(const std::string& path) {
  if (::mkdir(path.c_str(), 0700) != 0 && errno != EEXIST)
    throw OutputError(path + ": error: cannot make a simulator cache entry: " + std::strerror(errno));
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0)
    throw OutputError(path + ": error: cannot use a simulator cache entry: " + std::strerror(errno));
  if (S_ISLNK(st.st_mode)) refuse(path, "the entry is a symbolic link");
  if (!S_ISDIR(st.st_mode)) refuse(path, "the entry is not a directory");
  if (const std::string problem = ownership_problem(st); !problem.empty()) refuse(path, problem);
}

EntryLock::EntryLock(const std::string& entry, const std::function<void()>& waiting) {
  const std::string path = entry + "/lock";
  fd_.reset(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600));
  if (!fd_) throw OutputError(path + ": error: cannot open the cache entry's lock: " + std::strerror(errno));
  if (::flock(fd_.get(), LOCK_EX | LOCK_NB) == 0) return;
  if (errno != EWOULDBLOCK) throw OutputError(path + ": error: cannot lock the cache entry: " + std::strerror(errno));
  waiting();
  while (::flock(fd_.get(), LOCK_EX) != 0) {
    if (errno != EINTR) throw OutputError(path + ": error: cannot lock the cache entry: " + std::strerror(errno));
    check_interrupt();
  }
}

std::string entry_binary(const std::string& entry) { return entry + "/simulate"; }

CheckedBinary open_checked_binary(const std::string& entry) {
  CheckedBinary out;
  auto fail = [](std::string problem) { return CheckedBinary{UniqueFd(), std::move(problem)}; };
  const std::string path = entry_binary(entry);
  UniqueFd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW));
  if (!fd) {
    if (errno != ENOENT) out.problem = errno == ELOOP ? "it is a symbolic link" : std::strerror(errno);
    return out;
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) return fail(std::strerror(errno));
  if (!S_ISREG(st.st_mode)) return fail("it is not a regular file");
  if (const std::string problem = ownership_problem(st); !problem.empty()) return fail(problem);
  bool ok = false;
  const std::string record = read_small_file(record_path(entry), ok);
  if (!ok) return fail("it has no readable record of its hash (damaged, or made by an older pcdgen)");
  const std::string bytes = read_all(fd.get());
  if (record != record_for(bytes)) {
    std::istringstream fields(record);
    std::string kind, hash;
    std::size_t size = 0;
    fields >> kind >> hash >> size;
    out.problem = size != bytes.size()
                      ? fmt::format("it has {} bytes, {} were recorded (truncated or replaced)", bytes.size(), size)
                      : "its content hash differs from the recorded one (replaced or damaged)";
    return out;
  }
  out.fd = std::move(fd);
  return out;
}

void install_binary(const std::string& entry, const std::string& built) {
  UniqueFd fd(::open(built.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW));
  if (!fd) throw OutputError(built + ": error: cannot read the compiled simulator: " + std::strerror(errno));
  // Under a umask such as 002 the compiler writes the binary group-writable, which the owner check
  // would then refuse on every later run: the cache's binaries are private.
  if (::fchmod(fd.get(), 0700) != 0)
    throw OutputError(built + ": error: cannot make the compiled simulator private: " + std::strerror(errno));
  // The record first: a crash before the rename leaves an old binary that no longer matches it,
  // which is rebuilt; never an unchecked binary that is run.
  write_file_atomically(record_path(entry), record_for(read_all(fd.get())));
  std::error_code ec;
  fs::rename(built, entry_binary(entry), ec);
  if (ec) throw OutputError(entry_binary(entry) + ": error: cannot install the compiled simulator: " + ec.message());
}

}  // namespace pcdgen
