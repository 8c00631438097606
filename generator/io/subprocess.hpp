#pragma once
// Runs a helper program (Singular, the compiler, a compiled simulator, gnuplot) without a shell:
// argv is passed as it is to execvp, so no quote, space, `$(…)` or newline in a path or a name
// is ever interpreted. A script can go to its standard input and its standard output can come
// back. A wall-clock limit and an address-space limit keep a runaway computation (a Gröbner basis
// can explode) from hanging or exhausting the machine; on either, what was printed so far is kept,
// so finished parts of a batch survive.
//
// The child gets the user's environment without PCDGEN_ASLR_REEXEC, SIGPIPE at its default and
// an empty signal mask, no descriptors but 0, 1 and 2, and its own process group. The group is
// killed at the time limit; on SIGINT/SIGTERM/SIGHUP to pcdgen it gets that signal, then SIGKILL
// after 2 s, and the run throws Interrupted (see io/interrupt_guard.hpp); if pcdgen dies, even
// by SIGKILL, the child is killed too (PR_SET_PDEATHSIG).
#include <string>
#include <vector>

namespace pcdgen {

struct SubprocessResult {
  bool started = false;    // false: the program could not be executed (not installed)
  bool timed_out = false;  // killed at the wall-clock limit
  int exit_code = -1;      // -1 when killed by a signal
  std::string output;      // standard output (and standard error, with ChildStream::capture)
  std::string error;       // why it did not start, or how it ended, for messages
};

struct SubprocessLimits {
  double seconds = 60;              // wall clock; 0: none
  unsigned long memory_mib = 4096;  // RLIMIT_AS of the child; 0: none
};

// Where the child's standard output or standard error goes.
enum class ChildStream {
  capture,  // into SubprocessResult::output (for stderr: merged with stdout)
  discard,  // /dev/null
  inherit,  // pcdgen's own
  file,     // the descriptor `fd` (e.g. an open log file)
};
struct ChildOutput {
  ChildStream kind = ChildStream::capture;
  int fd = -1;
};

struct SubprocessOptions {
  SubprocessLimits limits;
  ChildOutput out{ChildStream::capture}, err{ChildStream::discard};
  // >= 0: execute this open file (fexecve) instead of looking argv[0] up in PATH, so the file
  // that was checked is the file that runs even if its name is replaced in between. argv[0] is
  // then only the child's name for itself.
  int executable_fd = -1;
  // How long a child asked to stop by pcdgen's own SIGINT/SIGTERM/SIGHUP may take to clean up
  // before it is killed (a study shutting down its cluster and removing its files needs longer
  // than a simulator).
  double grace_seconds = 2;
};

// Throws Interrupted if pcdgen received SIGINT/SIGTERM/SIGHUP while the child ran (the child has
// been stopped by then).
SubprocessResult run_process(const std::vector<std::string>& argv, const std::string& input,
                             const SubprocessOptions& options);

// Standard output captured, standard error discarded.
SubprocessResult run_subprocess(const std::vector<std::string>& argv, const std::string& input,
                                const SubprocessLimits& limits = {});

}  // namespace pcdgen
