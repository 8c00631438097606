#include "tune/dask_rollouts.hpp"

#include <fmt/format.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/content_hash.hpp"
#include "io/interrupt_guard.hpp"
#include "io/python_helper.hpp"
#include "io/unique_fd.hpp"

namespace pcdgen {

namespace {

// What the helper imports.
constexpr const char* kProbe = "from dask import distributed\n";
constexpr double kStartSeconds = 180;  // a LocalCluster's workers start within 60 s (_study_cluster)

std::string read_executable(int fd) {
  std::string bytes;
  char buffer[1 << 16];
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof buffer, at);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(std::string("cannot read the simulator: ") + std::strerror(errno));
    if (n == 0) return bytes;
    bytes.append(buffer, static_cast<std::size_t>(n));
    at += n;
  }
}

sockaddr_un socket_address(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.size() >= sizeof a.sun_path)
    throw std::runtime_error("the Dask helper's socket path is too long (" + path +
                             "): set TMPDIR to a shorter directory");
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  return a;
}

// -1 when nothing listens there (yet).
int connect_to(const std::string& path) {
  const sockaddr_un a = socket_address(path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

DaskRollouts::DaskRollouts(const DaskSettings& settings, int executable_fd, const std::string& work_directory)
    : socket_path_(work_directory + "/dask.sock") {
  socket_address(socket_path_);  // a path too long fails before anything starts
  std::string why;
  prepare_python_environment();
  const std::string python = find_python(kProbe, why);
  if (python.empty())
    throw std::runtime_error("no Python with Dask (" + why +
                             "): install Debian's python3-distributed (scripts/install-deps.sh), or set "
                             "PCDGEN_PYTHON to an interpreter that has it");
  // The checked binary's bytes, by its open descriptor (not by the cache's name, which could be
  // replaced in between), into the private work directory, with their hash for the helper.
  const std::string bytes = read_executable(executable_fd);
  const std::string copy = work_directory + "/simulate";
  write_file_atomically(copy, bytes);
  std::vector<std::string> argv = {python,        "-m", "pcdgen._tune_dask", "--socket",         socket_path_,
                                   "--simulator", copy, "--sha256",          content_hash(bytes)};
  if (!settings.scheduler.empty())
    argv.insert(argv.end(), {"--scheduler", settings.scheduler});
  else
    argv.insert(argv.end(), {"--workers", std::to_string(settings.workers)});
  thread_ = std::thread([helper = helper_, argv] {
    try {
      SubprocessOptions options;
      options.limits = {0, 0};  // it lives as long as the search; Dask needs address space
      options.out = {ChildStream::discard};
      options.err = {ChildStream::capture};
      options.grace_seconds = 30;  // it closes its cluster
      helper->result = run_process(argv, "", options);
    } catch (...) {
      helper->error = std::current_exception();
    }
    helper->done = true;
  });
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    if (helper_->done) {
      thread_.join();
      if (helper_->error) std::rethrow_exception(helper_->error);
      throw std::runtime_error(helper_->failure());
    }
    if (const int fd = connect_to(socket_path_); fd >= 0) {
      ::close(fd);  // the helper answers one connection at a time: this one only proves it listens
      break;
    }
    if (std::chrono::steady_clock::now() - start > std::chrono::duration<double>(kStartSeconds)) {
      thread_.detach();
      throw std::runtime_error(fmt::format("the Dask helper did not start within {:g} s", kStartSeconds));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

DaskRollouts::~DaskRollouts() {
  if (!thread_.joinable()) return;
  if (!helper_->done) {
    try {
      request(R"({"op": "stop"})");
    } catch (...) {  // it has ended, or will at pcdgen's exit (its parent-death signal)
    }
  }
  thread_.join();
}

std::string DaskRollouts::Helper::failure() const {
  std::string message = result.output;
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  if (message.empty()) message = result.started ? result.error : "cannot run it: " + result.error;
  return "on Dask: " + message;
}

std::string DaskRollouts::request(const std::string& line) {
  const int raw = connect_to(socket_path_);
  if (raw < 0) {
    check_interrupt();
    throw std::runtime_error(helper_->done ? helper_->failure() : "cannot reach the Dask helper");
  }
  const UniqueFd fd(raw);
  const std::string out = line + "\n";
  for (std::size_t sent = 0; sent < out.size();) {
    const ssize_t n = ::send(fd.get(), out.data() + sent, out.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(std::string("the Dask helper: ") + std::strerror(errno));
    sent += static_cast<std::size_t>(n);
  }
  ::shutdown(fd.get(), SHUT_WR);
  std::string reply;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::recv(fd.get(), buffer, sizeof buffer, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(std::string("the Dask helper: ") + std::strerror(errno));
    if (n == 0) break;
    reply.append(buffer, static_cast<std::size_t>(n));
  }
  check_interrupt();
  if (reply.empty()) throw std::runtime_error(helper_->done ? helper_->failure() : "the Dask helper did not answer");
  return reply;
}

std::vector<std::string> DaskRollouts::run(const std::vector<std::string>& arguments, unsigned first, int runs) {
  const nlohmann::json ask = {{"op", "run"}, {"arguments", arguments}, {"first", first}, {"runs", runs}};
  nlohmann::json reply;
  try {
    reply = nlohmann::json::parse(request(ask.dump()));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("the Dask helper's answer is unreadable: ") + e.what());
  }
  if (reply.contains("error")) throw std::runtime_error("on Dask: " + reply.at("error").get<std::string>());
  return reply.at("blocks").get<std::vector<std::string>>();
}

}  // namespace pcdgen
