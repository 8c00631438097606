#include "io/output_target.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>

#include "io/atomic_file.hpp"

namespace pcdgen {

namespace {

constexpr int max_symlink_hops = 40;  // as the kernel's ELOOP limit

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw OutputError(path + ": error: " + reason);
}

std::string parent_of(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

// -, /dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N: the descriptor itself, so that
// `--json /dev/stdout >> log` appends at the shell's offset instead of replacing log. `-` is
// standard output, as for every Unix tool (a file named - is ./-).
std::optional<int> descriptor_named(const std::string& path) {
  if (path == "-" || path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    if (path.rfind(prefix, 0) != 0) continue;
    const std::string digits = path.substr(prefix.size());
    if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
      return std::nullopt;
    return std::stoi(digits);
  }
  return std::nullopt;
}

OutputTarget descriptor_target(const std::string& path, int fd) {
  OutputTarget t;
  t.path = path;
  t.resolved = path;
  t.kind = TargetKind::descriptor;
  t.fd = fd;
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags == -1) fail(path, "descriptor " + std::to_string(fd) + " is not open");
  if ((flags & O_ACCMODE) == O_RDONLY) fail(path, "descriptor " + std::to_string(fd) + " is not open for writing");
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(path, std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail(path, "descriptor " + std::to_string(fd) + " is a directory");
  t.exists = true;
  t.mode = st.st_mode;
  t.dev = st.st_dev;
  t.ino = st.st_ino;
  return t;
}

// Like the kernel's fs.protected_symlinks: in a sticky world-writable directory (/tmp), a link
// owned by someone else is not followed, so nobody can redirect pcdgen's output elsewhere.
void refuse_foreign_link_in_sticky_directory(const std::string& path, const std::string& link,
                                             const struct stat& link_st) {
  struct stat dir {};
  if (::stat(parent_of(link).c_str(), &dir) != 0) return;
  const bool sticky_shared = (dir.st_mode & S_ISVTX) && (dir.st_mode & S_IWOTH);
  if (sticky_shared && link_st.st_uid != ::geteuid() && link_st.st_uid != dir.st_uid)
    fail(path, "the symbolic link " + link + " in a shared sticky directory belongs to another user: not followed");
}

// The nearest ancestor of `path` that exists but is no directory (for ENOTDIR messages).
std::string non_directory_ancestor(const std::string& path) {
  for (std::filesystem::path p = std::filesystem::path(path).parent_path(); !p.empty(); p = p.parent_path()) {
    struct stat st {};
    if (::stat(p.c_str(), &st) == 0 && !S_ISDIR(st.st_mode)) return p.string();
    if (p == p.parent_path()) break;
  }
  return "a parent";
}

// Whether anything (followed through links) is at `path`; an ancestor that is no directory counts
// as existing, so that check_directory names it.
bool is_existing_path(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 || errno != ENOENT;
}

void check_directory(const std::string& path, const std::string& directory) {
  struct stat st {};
  if (::stat(directory.c_str(), &st) != 0) {
    if (errno == ENOENT) fail(path, "directory " + directory + " does not exist");
    if (errno == ENOTDIR) fail(path, non_directory_ancestor(directory + "/.") + " is not a directory");
    fail(path, "directory " + directory + ": " + std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode)) fail(path, directory + " is not a directory");
}

}  // namespace

OutputTarget resolve_output_target(const std::string& path, MissingDirectories missing) {
  if (path.empty()) throw OutputError("pcdgen: error: an output file name is empty");
  std::string current = path;
  struct stat st {};
  bool exists = false;
  for (int hops = 0;; ++hops) {
    if (const auto fd = descriptor_named(current)) return descriptor_target(path, *fd);
    if (::lstat(current.c_str(), &st) != 0) {
      if (errno == ENOENT) break;  // to be created (the directory is checked below)
      if (errno == ENOTDIR) fail(path, non_directory_ancestor(current) + " is not a directory");
      fail(path, std::strerror(errno));
    }
    if (!S_ISLNK(st.st_mode)) {
      exists = true;
      break;
    }
    if (hops == max_symlink_hops) fail(path, "too many levels of symbolic links");
    refuse_foreign_link_in_sticky_directory(path, current, st);
    if (current.rfind("/proc/", 0) == 0) {
      // Another process's descriptor (its text is no path): only a device or a FIFO behind it.
      struct stat behind {};
      if (::stat(path.c_str(), &behind) != 0) fail(path, std::strerror(errno));
      if (!S_ISCHR(behind.st_mode) && !S_ISFIFO(behind.st_mode))
        fail(path, "a link into /proc that is not a device or a FIFO: refusing");
      OutputTarget t;
      t.path = path;
      t.resolved = current;
      t.open_path = path;
      t.kind = TargetKind::in_place;
      t.exists = true;
      t.mode = behind.st_mode;
      t.dev = behind.st_dev;
      t.ino = behind.st_ino;
      return t;
    }
    std::string text(4096, '\0');
    const ssize_t length = ::readlink(current.c_str(), text.data(), text.size());
    if (length < 0) fail(path, std::string("cannot read the symbolic link ") + current + ": " + std::strerror(errno));
    text.resize(static_cast<std::size_t>(length));
    current = !text.empty() && text[0] == '/' ? text : (std::filesystem::path(parent_of(current)) / text).string();
  }

  OutputTarget t;
  t.path = path;
  t.resolved = current;
  t.directory = parent_of(current);
  t.name = std::filesystem::path(current).filename().string();
  t.exists = exists;
  const std::string where = current == path ? "" : " (the symbolic link's target " + current + ")";
  if (!exists && missing == MissingDirectories::create && !is_existing_path(t.directory)) {
    // The directory is made later: the file's identity is its path below the nearest ancestor
    // that exists, which must be a directory.
    std::filesystem::path ancestor = std::filesystem::path(t.directory);
    while (!is_existing_path(ancestor.string()) && ancestor.has_parent_path() && ancestor != ancestor.parent_path())
      ancestor = ancestor.parent_path();
    const std::string base = ancestor.empty() || !is_existing_path(ancestor.string()) ? "." : ancestor.string();
    check_directory(path, base);
    if (t.name.empty() || t.name == "." || t.name == "..") fail(path, "is not a file name" + where);
    struct stat dir {};
    ::stat(base.c_str(), &dir);
    t.dev = dir.st_dev;
    t.ino = dir.st_ino;
    t.identity_is_directory = true;
    t.name = std::filesystem::path(current).lexically_relative(base).lexically_normal().string();
    return t;
  }
  if (!exists) {
    check_directory(path, t.directory);
    if (t.name.empty() || t.name == "." || t.name == "..") fail(path, "is not a file name" + where);
    struct stat dir {};
    ::stat(t.directory.c_str(), &dir);
    t.dev = dir.st_dev;
    t.ino = dir.st_ino;
    t.identity_is_directory = true;
    return t;
  }
  t.mode = st.st_mode;
  t.uid = st.st_uid;
  t.gid = st.st_gid;
  t.dev = st.st_dev;
  t.ino = st.st_ino;
  if (S_ISDIR(st.st_mode)) fail(path, "is a directory" + where);
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
    t.kind = TargetKind::in_place;
    t.open_path = current;
    return t;
  }
  if (S_ISBLK(st.st_mode)) fail(path, "is a block device" + where + ": refusing to write to it");
  if (S_ISSOCK(st.st_mode)) fail(path, "is a socket" + where + ": cannot write a file to it");
  if (!S_ISREG(st.st_mode)) fail(path, "is not a regular file" + where);
  if (st.st_nlink > 1)
    fail(path, "has " + std::to_string(st.st_nlink) + " hard links" + where +
                   ": pcdgen neither splits them nor writes through them (not atomic); remove it or write elsewhere");
  check_directory(path, t.directory);
  return t;
}

std::vector<OutputTarget> resolve_output_targets(const std::vector<std::string>& paths, MissingDirectories missing) {
  std::vector<OutputTarget> targets;
  for (const std::string& path : paths) {
    OutputTarget t = resolve_output_target(path, missing);
    for (const OutputTarget& earlier : targets) {
      const bool same = earlier.dev == t.dev && earlier.ino == t.ino &&
                        earlier.identity_is_directory == t.identity_is_directory &&
                        (!t.identity_is_directory || earlier.name == t.name);
      const bool streams = t.kind != TargetKind::replace && earlier.kind != TargetKind::replace;
      if (same && !streams) fail(path, "is the same file as " + earlier.path + ": each output needs a file of its own");
    }
    targets.push_back(std::move(t));
  }
  return targets;
}

}  // namespace pcdgen
