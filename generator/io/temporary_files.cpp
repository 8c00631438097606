#include "io/temporary_files.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <regex>

namespace pcdgen {

namespace {

constexpr int slot_count = 64;
constexpr std::size_t name_capacity = 64;

// Read by the signal handler: plain data, published through the atomic `used` flag.
struct Slot {
  std::atomic<bool> used{false};
  int directory_fd = -1;
  char name[name_capacity] = {};
};
std::array<Slot, slot_count> slots;
int registered = 0;
constexpr std::array<int, 3> signals = {SIGINT, SIGTERM, SIGHUP};
std::array<struct sigaction, 3> previous{};

extern "C" void remove_temporaries_and_die(int sig) {
  for (Slot& s : slots)
    if (s.used.load()) ::unlinkat(s.directory_fd, s.name, 0);
  for (std::size_t i = 0; i < signals.size(); ++i)
    if (signals[i] == sig) ::sigaction(sig, &previous[i], nullptr);
  ::raise(sig);
}

void install_handlers() {
  struct sigaction action {};
  action.sa_handler = remove_temporaries_and_die;
  sigemptyset(&action.sa_mask);
  for (std::size_t i = 0; i < signals.size(); ++i) {
    ::sigaction(signals[i], nullptr, &previous[i]);
    if (previous[i].sa_handler == SIG_IGN) continue;  // e.g. nohup: keep ignoring
    ::sigaction(signals[i], &action, nullptr);
  }
}

void restore_handlers() {
  for (std::size_t i = 0; i < signals.size(); ++i) ::sigaction(signals[i], &previous[i], nullptr);
}

}  // namespace

std::string temporary_name() {
  unsigned char bytes[8];
  if (::getrandom(bytes, sizeof bytes, 0) != static_cast<ssize_t>(sizeof bytes)) {
    std::random_device device;
    for (unsigned char& b : bytes) b = static_cast<unsigned char>(device());
  }
  char hex[17];
  for (int i = 0; i < 8; ++i) std::snprintf(hex + 2 * i, 3, "%02x", bytes[i]);
  return ".pcdgen-" + std::to_string(::getpid()) + "-" + hex + ".tmp";
}

int register_temporary(int directory_fd, const std::string& name) {
  if (name.size() >= name_capacity) return -1;
  for (int i = 0; i < slot_count; ++i) {
    Slot& s = slots[i];
    if (s.used.load()) continue;
    s.directory_fd = directory_fd;
    std::memcpy(s.name, name.c_str(), name.size() + 1);
    if (registered++ == 0) install_handlers();
    s.used.store(true);
    return i;
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot < 0) return;
  slots[slot].used.store(false);
  if (--registered == 0) restore_handlers();
}

void remove_stale_temporaries(int directory_fd) {
  const int fd = ::dup(directory_fd);
  if (fd < 0) return;
  DIR* dir = ::fdopendir(fd);
  if (!dir) {
    ::close(fd);
    return;
  }
  static const std::regex pattern(R"(\.pcdgen-([0-9]+)-[0-9a-f]{16}\.tmp)");
  ::rewinddir(dir);
  while (const dirent* entry = ::readdir(dir)) {
    std::cmatch m;
    if (!std::regex_match(entry->d_name, m, pattern)) continue;
    const long pid = std::strtol(m[1].str().c_str(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    struct stat st {};
    if (::fstatat(directory_fd, entry->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0) continue;
    if (S_ISREG(st.st_mode) && st.st_uid == ::geteuid()) ::unlinkat(directory_fd, entry->d_name, 0);
  }
  ::closedir(dir);
}

}  // namespace pcdgen
