// The named temporaries of io/temporary_files (used where O_TMPFILE is not available): names are
// unguessable and distinct, a terminating signal removes the registered ones before the process
// dies of it, and a later run removes those of a process that is gone but not those of a live one.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "io/temporary_files.hpp"

namespace fs = std::filesystem;

namespace {

struct TemporaryDirectory {
  fs::path path;
  int fd;
  TemporaryDirectory() {
    char name[] = "/tmp/pcdgen-temporaries-XXXXXX";
    path = ::mkdtemp(name);
    fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY);
  }
  ~TemporaryDirectory() {
    ::close(fd);
    fs::remove_all(path);
  }
  void touch(const std::string& name) const { std::ofstream(path / name) << "x"; }
};

TEST(TemporaryFiles, NamesAreDistinctAndCarryThePid) {
  std::set<std::string> names;
  const std::regex pattern(R"(\.pcdgen-([0-9]+)-[0-9a-f]{16}\.tmp)");
  for (int i = 0; i < 1000; ++i) {
    const std::string name = pcdgen::temporary_name();
    std::smatch m;
    ASSERT_TRUE(std::regex_match(name, m, pattern)) << name;
    EXPECT_EQ(std::stol(m[1].str()), ::getpid());
    names.insert(name);
  }
  EXPECT_EQ(names.size(), 1000u);
}

TEST(TemporaryFiles, TerminatingSignalRemovesRegisteredOnes) {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    TemporaryDirectory dir;
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      const std::string kept = pcdgen::temporary_name(), removed = pcdgen::temporary_name();
      dir.touch(removed);
      dir.touch("unregistered");
      const int slot = pcdgen::register_temporary(dir.fd, removed);
      if (slot < 0) ::_exit(10);
      dir.touch(kept);  // registered, then released: a signal leaves it alone
      pcdgen::unregister_temporary(pcdgen::register_temporary(dir.fd, kept));
      ::raise(sig);
      ::_exit(11);  // not reached: the handler re-raises with the default action
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
    EXPECT_EQ(WTERMSIG(status), sig);  // the process still dies of the signal
    std::set<std::string> left;
    for (const auto& e : fs::directory_iterator(dir.path)) left.insert(e.path().filename().string());
    EXPECT_EQ(left.size(), 2u);  // "unregistered" and the released one
    EXPECT_TRUE(left.count("unregistered"));
  }
}

TEST(TemporaryFiles, StaleOnesOfGoneProcessesAreRemoved) {
  TemporaryDirectory dir;
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  ::waitpid(gone, nullptr, 0);  // its pid now names no process (until reused, which this run does not)
  const std::string stale = ".pcdgen-" + std::to_string(gone) + "-0123456789abcdef.tmp";
  const std::string live = ".pcdgen-" + std::to_string(::getppid()) + "-0123456789abcdef.tmp";
  const std::string other = ".pcdgen-" + std::to_string(gone) + "-not-ours.tmp";
  for (const auto& n : {stale, live, other}) dir.touch(n);
  pcdgen::remove_stale_temporaries(dir.fd);
  EXPECT_FALSE(fs::exists(dir.path / stale));
  EXPECT_TRUE(fs::exists(dir.path / live));
  EXPECT_TRUE(fs::exists(dir.path / other));
}

}  // namespace
