#include "io/subprocess.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

namespace pcdgen {
namespace {

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

}  // namespace

SubprocessResult run_subprocess(const std::vector<std::string>& argv, const std::string& input,
                                const SubprocessLimits& limits) {
  SubprocessResult result;
  // A child that dies early must not take pcdgen with it when we write its remaining input.
  ::signal(SIGPIPE, SIG_IGN);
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
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: own process group (so a timeout kills everything it starts), pipes on 0/1, 2 silenced.
    ::setpgid(0, 0);
    ::dup2(to_child[0], 0);
    ::dup2(from_child[1], 1);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 2);
    rlimit as{limits.memory_mib << 20, limits.memory_mib << 20};
    ::setrlimit(RLIMIT_AS, &as);
    ::execvp(args[0], args.data());
    const int e = errno;
    [[maybe_unused]] auto n = ::write(exec_status[1], &e, sizeof e);
    ::_exit(127);
  }
  ::close(to_child[0]), ::close(from_child[1]), ::close(exec_status[1]);
  if (pid < 0) {
    result.error = std::strerror(errno);
    ::close(to_child[1]), ::close(from_child[0]), ::close(exec_status[0]);
    return result;
  }
  int exec_errno = 0;
  if (::read(exec_status[0], &exec_errno, sizeof exec_errno) == static_cast<ssize_t>(sizeof exec_errno)) {
    result.error = std::string("cannot run ") + argv[0] + ": " + std::strerror(exec_errno);
    ::close(exec_status[0]), ::close(to_child[1]), ::close(from_child[0]);
    ::waitpid(pid, nullptr, 0);
    return result;
  }
  ::close(exec_status[0]);
  result.started = true;

  int in_fd = to_child[1], out_fd = from_child[0];
  ::fcntl(in_fd, F_SETFL, O_NONBLOCK);
  std::size_t written = 0;
  if (input.empty()) close_fd(in_fd);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limits.seconds);
  char buffer[65536];
  while (out_fd >= 0) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      result.timed_out = true;
      ::kill(-pid, SIGKILL);
      break;
    }
    pollfd fds[2];
    int count = 0;
    fds[count++] = {out_fd, POLLIN, 0};
    if (in_fd >= 0) fds[count++] = {in_fd, POLLOUT, 0};
    if (::poll(fds, count, static_cast<int>(std::min<long long>(left.count(), 1000))) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t n = ::read(out_fd, buffer, sizeof buffer);
      if (n > 0)
        result.output.append(buffer, static_cast<std::size_t>(n));
      else if (n == 0 || errno != EAGAIN)
        close_fd(out_fd);
    }
    if (count == 2 && (fds[1].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t n = ::write(in_fd, input.data() + written, input.size() - written);
      if (n > 0) written += static_cast<std::size_t>(n);
      if (n < 0 && errno != EAGAIN) close_fd(in_fd);
      if (written == input.size()) close_fd(in_fd);
    }
  }
  close_fd(in_fd), close_fd(out_fd);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status))
    result.exit_code = WEXITSTATUS(status);
  else if (result.timed_out)
    result.error = "stopped at the time limit";
  else
    result.error = std::string("ended by signal ") + std::to_string(WTERMSIG(status));
  return result;
}

}  // namespace pcdgen
