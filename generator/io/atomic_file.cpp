#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "io/budget.hpp"
#include "io/output_target.hpp"
#include "io/temporary_files.hpp"

namespace pcdgen {

namespace {

[[noreturn]] void fail(const OutputTarget& t, const std::string& reason) {
  throw OutputError(t.path + ": error: " + reason);
}

std::string errno_text() { return std::strerror(errno); }

// write(2) until done. SIGPIPE is held back, so a FIFO whose reader has gone is an error message
// (EPIPE), not a silent death.
bool write_all(int fd, const std::string& content) {
  sigset_t pipe_signal, old_mask;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  sigset_t pending;
  sigemptyset(&pending);
  ::pthread_sigmask(SIG_BLOCK, &pipe_signal, &old_mask);
  const bool was_pending = ::sigpending(&pending) == 0 && sigismember(&pending, SIGPIPE);
  std::size_t done = 0;
  bool ok = true;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = false;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  const int saved = errno;
  if (!ok && saved == EPIPE && !was_pending) {
    const struct timespec zero {};
    ::sigtimedwait(&pipe_signal, nullptr, &zero);
  }
  ::pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  errno = saved;
  return ok;
}

// One regular file on its way: its directory, and its content in an anonymous or named temporary.
struct Temporary {
  const OutputTarget* target = nullptr;
  const std::string* content = nullptr;
  int directory_fd = -1;
  int fd = -1;
  std::string name;  // named temporary (fallback), empty while anonymous
  int slot = -1;     // its signal-cleanup registration

  Temporary() = default;
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;
  ~Temporary() {
    if (fd >= 0) ::close(fd);
    forget_name(true);
    if (directory_fd >= 0) ::close(directory_fd);
  }
  void forget_name(bool remove) {
    if (name.empty()) return;
    if (remove) ::unlinkat(directory_fd, name.c_str(), 0);
    unregister_temporary(slot);
    slot = -1;
    name.clear();
  }
};

int open_named(Temporary& t, mode_t mode) {
  for (int attempt = 0; attempt < 8; ++attempt) {
    t.name = temporary_name();
    t.slot = register_temporary(t.directory_fd, t.name);
    const int fd = ::openat(t.directory_fd, t.name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
    if (fd >= 0) return fd;
    const int saved = errno;
    unregister_temporary(t.slot);
    t.slot = -1;
    t.name.clear();
    errno = saved;
    if (saved != EEXIST) return -1;
  }
  return -1;
}

void fill(Temporary& t) {
  const OutputTarget& target = *t.target;
  if (!write_all(t.fd, *t.content)) fail(target, "writing failed in " + target.directory + ": " + errno_text());
  if (target.exists) {
    // The replacement keeps the old file's permissions (and, where allowed, its owner).
    ::fchmod(t.fd, target.mode & 07777);
    if (::geteuid() == 0) (void)::fchown(t.fd, target.uid, target.gid);
  }
  if (::fsync(t.fd) != 0 && errno != EINVAL) fail(target, "writing failed (fsync): " + errno_text());
}

void create(Temporary& t) {
  const OutputTarget& target = *t.target;
  t.directory_fd = ::open(target.directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (t.directory_fd < 0) fail(target, "cannot open directory " + target.directory + ": " + errno_text());
  remove_stale_temporaries(t.directory_fd);
  constexpr mode_t mode = 0666;  // less the umask
  t.fd = ::openat(t.directory_fd, ".", O_TMPFILE | O_WRONLY | O_CLOEXEC, mode);
  if (t.fd < 0 && (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL || errno == ENOENT))
    t.fd = open_named(t, mode);  // a file system without O_TMPFILE
  if (t.fd < 0) fail(target, "cannot create a file in " + target.directory + ": " + errno_text());
  fill(t);
}

// Gives an anonymous temporary a name, so it can be renamed over the target.
void name_anonymous(Temporary& t) {
  if (!t.name.empty()) return;
  const std::string proc = "/proc/self/fd/" + std::to_string(t.fd);
  for (int attempt = 0; attempt < 8; ++attempt) {
    t.name = temporary_name();
    t.slot = register_temporary(t.directory_fd, t.name);
    if (::linkat(AT_FDCWD, proc.c_str(), t.directory_fd, t.name.c_str(), AT_SYMLINK_FOLLOW) == 0) return;
    const int saved = errno;
    unregister_temporary(t.slot);
    t.slot = -1;
    t.name.clear();
    if (saved != EEXIST) break;
  }
  // No /proc: write the content again to a named temporary.
  ::close(t.fd);
  t.fd = open_named(t, 0666);
  if (t.fd < 0) fail(*t.target, "cannot create a file in " + t.target->directory + ": " + errno_text());
  fill(t);
}

void write_in_place(const OutputTarget& target, const std::string& content) {
  int fd = target.fd;
  if (target.kind == TargetKind::in_place) {
    // No O_CREAT, no O_TRUNC: the device or FIFO stays what it is. A FIFO waits for its reader.
    do fd = ::open(target.open_path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    while (fd < 0 && errno == EINTR);
    if (fd < 0) fail(target, "cannot open for writing: " + errno_text());
  } else if (fd == STDOUT_FILENO) {
    std::cout.flush();
    std::fflush(stdout);
  }
  const bool ok = write_all(fd, content);
  const int saved = errno;
  if (target.kind == TargetKind::in_place) ::close(fd);
  errno = saved;
  if (!ok) fail(target, "writing failed: " + errno_text());
}

}  // namespace

void check_output_files(const std::vector<std::string>& paths, const std::vector<std::string>& inputs,
                        bool create_directories) {
  const std::vector<OutputTarget> targets =
      resolve_output_targets(paths, create_directories ? MissingDirectories::create : MissingDirectories::refuse);
  for (const std::string& input : inputs) {
    struct stat in {};
    if (::stat(input.c_str(), &in) != 0 || !S_ISREG(in.st_mode)) continue;  // a pipe or /dev/stdin: nothing to protect
    for (const OutputTarget& t : targets)
      if (t.exists && !t.identity_is_directory && t.dev == in.st_dev && t.ino == in.st_ino)
        throw OutputError(t.path + ": error: is the input spec " + input + ": pcdgen never writes over its input");
  }
}

void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  const budget::WriteGuard guard;  // the time-budget watchdog never stops the process mid-set
  std::vector<std::string> paths;
  for (const auto& f : files) paths.push_back(f.first);
  const std::vector<OutputTarget> targets = resolve_output_targets(paths);

  std::vector<Temporary> temporaries(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (targets[i].kind != TargetKind::replace) continue;
    temporaries[i].target = &targets[i];
    temporaries[i].content = &files[i].second;
    create(temporaries[i]);
  }
  // Devices and FIFOs cannot be rolled back: they are written when every temporary is complete,
  // and before any rename, so that their failure too leaves the regular files as they were.
  for (std::size_t i = 0; i < files.size(); ++i)
    if (targets[i].kind != TargetKind::replace) write_in_place(targets[i], files[i].second);
  for (Temporary& t : temporaries) {
    if (!t.target) continue;
    name_anonymous(t);
    if (::renameat(t.directory_fd, t.name.c_str(), t.directory_fd, t.target->name.c_str()) != 0)
      fail(*t.target, "cannot rename into place: " + errno_text());
    t.forget_name(false);
  }
  for (Temporary& t : temporaries)
    if (t.target) ::fsync(t.directory_fd);  // the renames survive a crash
}

void write_file_atomically(const std::string& path, const std::string& content) {
  write_files_atomically({{path, content}});
}

}  // namespace pcdgen
