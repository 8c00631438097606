#include "io/interrupt_guard.hpp"

#include <signal.h>

#include <string>

namespace pcdgen {
namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
volatile sig_atomic_t pending = 0;
int depth = 0;
struct sigaction previous[3];
bool installed[3];

extern "C" void record(int signal) {
  if (!pending) pending = signal;
}

}  // namespace

Interrupted::Interrupted(int signal)
    : std::runtime_error("interrupted by signal " + std::to_string(signal)), signal_(signal) {}

InterruptGuard::InterruptGuard() {
  if (depth++ > 0) return;
  pending = 0;
  struct sigaction action {};
  action.sa_handler = record;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking poll, flock or waitpid returns EINTR and looks
  for (int i = 0; i < 3; ++i) {
    // A signal the caller ignores (nohup ignores SIGHUP, a shell ignores SIGINT for background
    // jobs) stays ignored.
    sigaction(kSignals[i], nullptr, &previous[i]);
    installed[i] = previous[i].sa_handler != SIG_IGN;
    if (installed[i]) sigaction(kSignals[i], &action, nullptr);
  }
}

InterruptGuard::~InterruptGuard() {
  if (--depth > 0) return;
  for (int i = 0; i < 3; ++i)
    if (installed[i]) sigaction(kSignals[i], &previous[i], nullptr);
  if (const int signal = pending) {
    pending = 0;
    // End the way the signal would have ended us, now that the cleanup has run. A caller that had
    // its own handler installed gets it called instead.
    raise(signal);
  }
}

int pending_interrupt() { return pending; }

void check_interrupt() {
  if (const int signal = pending) throw Interrupted(signal);
}

}  // namespace pcdgen
