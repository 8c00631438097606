#include "io/subprocess.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "io/interrupt_guard.hpp"

extern char** environ;

namespace pcdgen {
namespace {

using Clock = std::chrono::steady_clock;

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// The user's environment, less what only made sense inside pcdgen.
std::vector<std::string> child_environment() {
  std::vector<std::string> out;
  for (char** e = environ; e && *e; ++e)
    if (std::strncmp(*e, "PCDGEN_ASLR_REEXEC=", 19) != 0) out.emplace_back(*e);
  return out;
}

std::vector<char*> pointers(const std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (const auto& s : strings) out.push_back(const_cast<char*>(s.c_str()));
  out.push_back(nullptr);
  return out;
}

// In the child, between fork and exec: only async-signal-safe calls (pcdgen may have threads).
void redirect(const ChildOutput& where, int target, int pipe_end, int null) {
  switch (where.kind) {
    case ChildStream::capture:
      ::dup2(pipe_end, target);
      break;
    case ChildStream::discard:
      ::dup2(null, target);
      break;
    case ChildStream::inherit:
      break;
    case ChildStream::file:
      ::dup2(where.fd, target);
      break;
  }
}

[[noreturn]] void exec_child(const SubprocessOptions& options, pid_t parent, int in, int out, int status_fd,
                             char** args, char** envp) {
  ::setpgid(0, 0);
  // If pcdgen dies (even by SIGKILL), so does the child: no orphaned simulator keeps running.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);
  ::signal(SIGPIPE, SIG_DFL);  // pcdgen ignores it; an ignored signal would survive exec
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  const int null = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  ::dup2(in, 0);
  redirect(options.out, 1, out, null);
  redirect(options.err, 2, out, null);
  // Descriptors pcdgen opened without O_CLOEXEC (a lock file, a log) do not leak into the child.
  ::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
  if (options.limits.memory_mib > 0) {
    rlimit as{options.limits.memory_mib << 20, options.limits.memory_mib << 20};
    ::setrlimit(RLIMIT_AS, &as);
  }
  if (options.executable_fd >= 0)
    ::fexecve(options.executable_fd, args, envp);
  else
    ::execvpe(args[0], args, envp);
  const int e = errno;
  [[maybe_unused]] auto n = ::write(status_fd, &e, sizeof e);
  ::_exit(127);
}

// Waits for the child for at most `seconds`; true if it was reaped.
bool wait_for(pid_t pid, int& status, double seconds) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR)) return true;
    if (Clock::now() >= deadline) return false;
    ::poll(nullptr, 0, 20);
  }
}

void reap(pid_t pid, int& status) {
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

// Asks the child's process group to stop, then makes it.
void stop_group(pid_t pid, int& status, int signal, double grace_seconds = 2) {
  ::kill(-pid, signal);
  if (signal == SIGKILL || !wait_for(pid, status, grace_seconds)) {
    ::kill(-pid, SIGKILL);
    reap(pid, status);
  }
  ::kill(-pid, SIGKILL);  // anything the child started that is still about
}

}  // namespace

SubprocessResult run_process(const std::vector<std::string>& argv, const std::string& input,
                             const SubprocessOptions& options) {
  SubprocessResult result;
  if (argv.empty()) return result.error = "no program", result;
  // A child that dies early must not take pcdgen with it when we write its remaining input.
  ::signal(SIGPIPE, SIG_IGN);
  // Without an outer guard this one re-raises a signal once the child has been stopped.
  InterruptGuard guard;
  int to_child[2], from_child[2], exec_status[2];
  if (::pipe2(to_child, O_CLOEXEC) != 0) return result.error = std::strerror(errno), result;
  if (::pipe2(from_child, O_CLOEXEC) != 0) {
    ::close(to_child[0]), ::close(to_child[1]);
    return result.error = std::strerror(errno), result;
  }
  if (::pipe2(exec_status, O_CLOEXEC) != 0) {
    ::close(to_child[0]), ::close(to_child[1]), ::close(from_child[0]), ::close(from_child[1]);
    return result.error = std::strerror(errno), result;
  }
  const std::vector<std::string> environment = child_environment();
  std::vector<char*> args = pointers(argv), envp = pointers(environment);

  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) exec_child(options, parent, to_child[0], from_child[1], exec_status[1], args.data(), envp.data());
  ::close(to_child[0]), ::close(from_child[1]), ::close(exec_status[1]);
  if (pid < 0) {
    result.error = std::strerror(errno);
    ::close(to_child[1]), ::close(from_child[0]), ::close(exec_status[0]);
    return result;
  }
  // Also here, so that a signal to the group cannot miss a child that has not run setpgid yet.
  ::setpgid(pid, pid);
  int exec_errno = 0;
  ssize_t got;
  while ((got = ::read(exec_status[0], &exec_errno, sizeof exec_errno)) < 0 && errno == EINTR) {
  }
  ::close(exec_status[0]);
  if (got == static_cast<ssize_t>(sizeof exec_errno)) {
    result.error = std::string("cannot run ") + argv[0] + ": " + std::strerror(exec_errno);
    ::close(to_child[1]), ::close(from_child[0]);
    int status = 0;
    reap(pid, status);
    return result;
  }
  result.started = true;

  int in_fd = to_child[1], out_fd = from_child[0];
  ::fcntl(in_fd, F_SETFL, O_NONBLOCK);
  std::size_t written = 0;
  if (input.empty()) close_fd(in_fd);
  const bool limited = options.limits.seconds > 0;
  const auto deadline = Clock::now() + std::chrono::duration<double>(limited ? options.limits.seconds : 0);
  char buffer[65536];
  int status = 0, interrupt = 0;
  bool reaped = false;
  for (;;) {
    if ((interrupt = pending_interrupt())) {
      stop_group(pid, status, interrupt, options.grace_seconds);
      reaped = true;
      break;
    }
    long long wait_ms = 250;
    if (limited) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) {
        result.timed_out = true;
        stop_group(pid, status, SIGKILL);
        reaped = true;
        break;
      }
      wait_ms = std::min(wait_ms, static_cast<long long>(left));
    }
    if (out_fd < 0 && in_fd < 0) {
      // Nothing to relay (output inherited or already closed): wait for the exit itself.
      const pid_t r = ::waitpid(pid, &status, WNOHANG);
      if (r == pid || (r < 0 && errno != EINTR)) {
        reaped = true;
        break;
      }
      ::poll(nullptr, 0, static_cast<int>(std::min(wait_ms, 20LL)));
      continue;
    }
    pollfd fds[2];
    int count = 0, out_index = -1, in_index = -1;
    if (out_fd >= 0) out_index = count, fds[count++] = {out_fd, POLLIN, 0};
    if (in_fd >= 0) in_index = count, fds[count++] = {in_fd, POLLOUT, 0};
    if (::poll(fds, count, static_cast<int>(wait_ms)) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (out_index >= 0 && (fds[out_index].revents & (POLLIN | POLLHUP | POLLERR))) {
      const ssize_t n = ::read(out_fd, buffer, sizeof buffer);
      if (n > 0)
        result.output.append(buffer, static_cast<std::size_t>(n));
      else if (n == 0 || (errno != EAGAIN && errno != EINTR))
        close_fd(out_fd);
    }
    if (in_index >= 0 && (fds[in_index].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t n = ::write(in_fd, input.data() + written, input.size() - written);
      if (n > 0) written += static_cast<std::size_t>(n);
      if (n < 0 && errno != EAGAIN && errno != EINTR) close_fd(in_fd);
      if (written == input.size()) close_fd(in_fd);
    }
  }
  close_fd(in_fd), close_fd(out_fd);
  if (!reaped) reap(pid, status);
  if (interrupt) throw Interrupted(interrupt);
  if (WIFEXITED(status))
    result.exit_code = WEXITSTATUS(status);
  else if (result.timed_out)
    result.error = "stopped at the time limit";
  else
    result.error = std::string("ended by signal ") + std::to_string(WTERMSIG(status));
  return result;
}

SubprocessResult run_subprocess(const std::vector<std::string>& argv, const std::string& input,
                                const SubprocessLimits& limits) {
  SubprocessOptions options;
  options.limits = limits;
  return run_process(argv, input, options);
}

}  // namespace pcdgen
