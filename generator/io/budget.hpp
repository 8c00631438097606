#pragma once
// The resource budget of one pcdgen command: a wall-clock budget for the whole run and a bound on
// its address space (docs/cli.md, "Budgets"). GiNaC and CLN computations cannot be interrupted
// cooperatively, so a watchdog thread enforces the time: when the budget is spent it prints
// "SPEC: error: time budget of N s exceeded during <phase> (override with --time-budget)", kills
// every child process (Singular, the compiler, simulators) and ends pcdgen with exit 1. Output
// files are written under a WriteGuard: the watchdog waits for a write under way to finish and
// stops the process between writes, so it never leaves a partial or half-renamed file. The
// memory bound is RLIMIT_AS; an allocation beyond it surfaces as std::bad_alloc, which the
// command line reports as "memory limit of X exceeded during <phase>" (exit 1).
#include <string>

namespace pcdgen::budget {

// Starts the watchdog (seconds <= 0: none) and sets the address-space limit (mib == 0: none).
// `where` names the input in the messages, as diagnostics do (SourceLocation::str() of the spec
// file: io/ sits below spec/, so the caller formats it). Call once per process.
void start(const std::string& where, double seconds, unsigned long memory_mib);
// Held while output files are written (all files of one all-or-nothing set): the watchdog does
// not end the process while one is alive, and once the budget is spent no new write starts.
class WriteGuard {
 public:
  WriteGuard();
  ~WriteGuard();
  WriteGuard(const WriteGuard&) = delete;
  WriteGuard& operator=(const WriteGuard&) = delete;
};

// main() is about to report its result (success or an error): from now on the watchdog does not
// fire. If it already has, this never returns: the watchdog's exit 1 and message win over an
// error that its killing of a child process caused in the main thread.
void settle();

// The phase the run is in, for the messages ("reading", "model", "decomposition", ...).
// While an exception unwinds the stack, a Phase leaves its name in place, so that the handler in
// main() can still say where the run failed.
class Phase {
 public:
  explicit Phase(const char* name);
  ~Phase();
  Phase(const Phase&) = delete;
  Phase& operator=(const Phase&) = delete;

 private:
  const char* previous_;
  int exceptions_;
};
const char* current_phase();

// "SPEC: error: memory limit of 8 GiB exceeded during <phase> (override with --memory-limit)".
std::string memory_exceeded_message();

// Whether the address-space limit can be applied in this build (not under ASan/TSan/MSan, whose
// shadow memory needs terabytes of address space).
bool memory_limit_supported();

}  // namespace pcdgen::budget
