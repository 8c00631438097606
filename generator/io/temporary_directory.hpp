#pragma once
// A private directory for the intermediate files of one run (the simulator's CSV and JSON, a
// gnuplot script, a build without a cache): made by mkdtemp (mode 0700, an unpredictable name,
// in $TMPDIR or /tmp) and removed with everything in it when the object goes, on success, on an
// exception and, under an InterruptGuard, on SIGINT/SIGTERM/SIGHUP. Only kill -9 can leave one.
#include <string>

namespace pcdgen {

class TemporaryDirectory {
 public:
  // `purpose` becomes part of the name (pcdgen-<purpose>-XXXXXX); throws OutputError on failure.
  explicit TemporaryDirectory(const std::string& purpose);
  ~TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;

  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace pcdgen
