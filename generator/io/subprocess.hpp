#pragma once
// Runs a helper program (Singular) without a shell: argv is passed as it is, the script goes to
// its standard input, its standard output comes back. A wall-clock limit and an address-space
// limit keep a runaway computation (a Gröbner basis can explode) from hanging or exhausting the
// machine; on either, what was printed so far is kept, so finished parts of a batch survive.
#include <string>
#include <vector>

namespace pcdgen {

struct SubprocessResult {
  bool started = false;    // false: the program could not be executed (not installed)
  bool timed_out = false;  // killed at the wall-clock limit
  int exit_code = -1;      // -1 when killed by a signal
  std::string output;      // standard output (standard error is discarded)
  std::string error;       // why it did not start, or how it ended, for messages
};

struct SubprocessLimits {
  double seconds = 60;              // wall clock
  unsigned long memory_mib = 4096;  // RLIMIT_AS of the child
};

// `argv[0]` is looked up in PATH (execvp); nothing is interpreted by a shell.
SubprocessResult run_subprocess(const std::vector<std::string>& argv, const std::string& input,
                                const SubprocessLimits& limits = {});

}  // namespace pcdgen
