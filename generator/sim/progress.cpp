#include "sim/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <exception>

namespace pcdgen {

Progress::Progress(std::string what, bool quiet)
    : what_(std::move(what)),
      active_(!quiet),
      terminal_(::isatty(STDERR_FILENO) == 1),
      exceptions_(std::uncaught_exceptions()),
      start_(std::chrono::steady_clock::now()) {
  if (!active_) return;
  if (!terminal_) {
    std::fputs(fmt::format("pcdgen: {}…\n", what_).c_str(), stderr);
    return;
  }
  std::fputs(fmt::format("pcdgen: {}…", what_).c_str(), stderr);
  thread_ = std::thread([this] { tick(); });
}

void Progress::tick() {
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stop_; })) {
    const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(std::chrono::steady_clock::now() - start_);
    std::fputs(fmt::format("\rpcdgen: {}… {} s", what_, seconds.count()).c_str(), stderr);
  }
}

Progress::~Progress() {
  if (!active_) return;
  if (thread_.joinable()) {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const bool failed = std::uncaught_exceptions() > exceptions_;
  std::fputs(fmt::format("{}pcdgen: {}: {} {:.1f} s\n", terminal_ ? "\r\033[K" : "", what_,
                         failed ? "stopped after" : "done in", seconds)
                 .c_str(),
             stderr);
}

}  // namespace pcdgen
