#pragma once
// Ctrl-C, kill and a closed terminal (SIGINT, SIGTERM, SIGHUP) must not leave a simulator running
// or a temporary directory behind. While an InterruptGuard lives, those signals are recorded
// instead of ending pcdgen at once: run_process stops its child, `check_interrupt` throws
// Interrupted, destructors clean up, and the outermost guard's destructor re-raises the signal,
// so pcdgen still ends by it (exit status 128 + signal in a shell) once its files are gone.
#include <stdexcept>

namespace pcdgen {

class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

// The signal recorded since the outermost guard was made, or 0.
int pending_interrupt();
// Throws Interrupted if a signal is pending.
void check_interrupt();

}  // namespace pcdgen
