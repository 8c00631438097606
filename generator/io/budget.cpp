#include "io/budget.hpp"

#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cln/malloc.h>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <new>
#include <set>
#include <thread>
#include <vector>

namespace pcdgen::budget {
namespace {

std::atomic<const char*> g_phase{"startup"};
std::string g_where;  // the spec as the messages name it
double g_seconds = 0;
unsigned long g_memory_mib = 0;
std::mutex g_mutex;
std::condition_variable g_wake;
int g_writers = 0;  // WriteGuards alive
bool g_expired = false;
bool g_settled = false;  // main() is ending: the watchdog stands down

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

std::string mib_text(unsigned long mib) {
  char buf[32];
  if (mib % 1024 == 0)
    std::snprintf(buf, sizeof buf, "%lu GiB", mib / 1024);
  else
    std::snprintf(buf, sizeof buf, "%lu MiB", mib);
  return buf;
}

// Every descendant of this process (children of children too), from /proc: the std::system
// children (compiler, simulator, gnuplot) share our process group, Singular has its own.
std::vector<pid_t> descendants() {
  std::map<pid_t, std::vector<pid_t>> children;
  if (DIR* dir = ::opendir("/proc")) {
    while (const dirent* entry = ::readdir(dir)) {
      const pid_t pid = static_cast<pid_t>(std::atol(entry->d_name));
      if (pid <= 0) continue;
      std::ifstream stat(std::string("/proc/") + entry->d_name + "/stat");
      std::string line;
      if (!std::getline(stat, line)) continue;
      const std::size_t close = line.rfind(')');  // the command name may contain anything
      if (close == std::string::npos) continue;
      char state = 0;
      int ppid = 0;
      if (std::sscanf(line.c_str() + close + 1, " %c %d", &state, &ppid) == 2) children[ppid].push_back(pid);
    }
    ::closedir(dir);
  }
  std::vector<pid_t> out, todo = {::getpid()};
  while (!todo.empty()) {
    const pid_t p = todo.back();
    todo.pop_back();
    for (pid_t c : children[p]) out.push_back(c), todo.push_back(c);
  }
  return out;
}

[[noreturn]] void expire() {
  const std::string message = g_where + ": error: time budget of " + seconds_text(g_seconds) + " s exceeded during " +
                              current_phase() + " (override with --time-budget)\n";
  [[maybe_unused]] const auto n = ::write(2, message.data(), message.size());
  // Freeze the whole tree first (a stopped process neither forks nor exits, so no grandchild is
  // orphaned out of reach while we look), rescanning until nothing new appears; then kill it.
  std::set<pid_t> seen;
  for (int round = 0; round < 16; ++round) {
    bool fresh = false;
    for (pid_t pid : descendants())
      if (seen.insert(pid).second) ::kill(pid, SIGSTOP), fresh = true;
    if (!fresh) break;
  }
  for (pid_t pid : seen) ::kill(pid, SIGKILL);
  ::_exit(1);
}

void watchdog() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(g_seconds);
  std::this_thread::sleep_until(deadline);
  std::unique_lock lock(g_mutex);
  if (g_settled) return;  // main() is already reporting its result
  g_expired = true;       // no write starts from now on
  g_wake.wait(lock, [] { return g_writers == 0; });
  expire();
}

// CLN allocates through its own hook, which by default aborts when memory runs out.
void* cln_allocate(std::size_t size) {
  if (void* p = std::malloc(size)) return p;
  throw std::bad_alloc();
}

}  // namespace

bool memory_limit_supported() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
  return false;
#else
  return true;
#endif
#else
  return true;
#endif
}

void start(const std::string& where, double seconds, unsigned long memory_mib) {
  g_where = where;
  g_seconds = seconds;
  cln::malloc_hook = cln_allocate;
  if (seconds > 0) std::thread(watchdog).detach();  // before the limit: a thread needs its stack
  if (memory_mib > 0 && memory_limit_supported()) {
    rlimit limit{};
    if (::getrlimit(RLIMIT_AS, &limit) == 0) {
      const rlim_t wanted = static_cast<rlim_t>(memory_mib) << 20;
      // Only the soft limit, so that children (Singular) may set their own.
      if (limit.rlim_max == RLIM_INFINITY || wanted < limit.rlim_max) {
        limit.rlim_cur = wanted;
        if (::setrlimit(RLIMIT_AS, &limit) == 0) g_memory_mib = memory_mib;
      }
    }
  }
}

thread_local int t_guards = 0;  // nested guards of this thread (a set of files, then each file)

WriteGuard::WriteGuard() {
  std::unique_lock lock(g_mutex);
  // Past the budget the watchdog is about to end the process: wait for it, write nothing.
  // A nested guard does not wait: its outer write is under way and must finish.
  if (t_guards == 0) g_wake.wait(lock, [] { return !g_expired; });
  ++t_guards;
  ++g_writers;
}

WriteGuard::~WriteGuard() {
  {
    const std::lock_guard lock(g_mutex);
    --t_guards;
    --g_writers;
  }
  g_wake.notify_all();
}

void settle() {
  // Blocks for good if the watchdog is already ending the process (it holds the mutex until _exit).
  const std::lock_guard lock(g_mutex);
  g_settled = true;
}

Phase::Phase(const char* name) : previous_(g_phase.exchange(name)), exceptions_(std::uncaught_exceptions()) {}
Phase::~Phase() {
  if (std::uncaught_exceptions() <= exceptions_) g_phase.store(previous_);
}
const char* current_phase() { return g_phase.load(); }

std::string memory_exceeded_message() {
  const std::string where = g_where + ": error: ";
  if (g_memory_mib == 0) return where + "out of memory during " + current_phase();
  return where + "memory limit of " + mib_text(g_memory_mib) + " exceeded during " + current_phase() +
         " (override with --memory-limit)";
}

}  // namespace pcdgen::budget
