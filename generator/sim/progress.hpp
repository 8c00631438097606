#pragma once
// Progress of a long step (compiling the simulator, plotting) on standard error, never on standard
// output, which may carry a document (`-`). On a terminal the line is rewritten in place once a
// second with the time so far ("pcdgen: compiling the simulator… 12 s"); otherwise a log gets two
// plain lines, when the step starts and when it ends, and no carriage returns. Quiet: nothing.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace pcdgen {

class Progress {
 public:
  Progress(std::string what, bool quiet);
  ~Progress();  // ends the line: "done in N s", or "stopped after N s" when an exception unwinds
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

 private:
  void tick();
  std::string what_;
  bool active_ = false, terminal_ = false, stop_ = false;
  int exceptions_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread thread_;
};

}  // namespace pcdgen
