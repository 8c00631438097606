// io/subprocess: programs run from an argument vector without a shell, with the user's
// environment less PCDGEN_ASLR_REEXEC, default SIGPIPE, no leaked descriptors, the chosen output
// routing, a working time limit, and fexecve of an open binary.
#include "io/subprocess.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>

#include "io/temporary_directory.hpp"
#include "io/text.hpp"

namespace {

using pcdgen::ChildStream;
using pcdgen::run_process;
using pcdgen::SubprocessOptions;

TEST(subprocess, ArgumentsAreNotInterpretedByAShell) {
  const std::string hostile = "$(touch PWNED); `touch PWNED` 'q\" \n* > out";
  const auto r = run_process({"printf", "%s", hostile}, "", {});
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, hostile);
}

TEST(subprocess, EnvironmentIsTheUsersWithoutTheReexecMarker) {
  ::setenv("PCDGEN_ASLR_REEXEC", "1", 1);
  ::setenv("PCDGEN_SUBPROCESS_TEST", "kept", 1);
  const auto r = run_process({"sh", "-c", "echo ${PCDGEN_ASLR_REEXEC-unset} $PCDGEN_SUBPROCESS_TEST"}, "", {});
  ::unsetenv("PCDGEN_ASLR_REEXEC");
  EXPECT_EQ(r.output, "unset kept\n");
}

TEST(subprocess, ChildHasDefaultSigpipe) {
  // pcdgen ignores SIGPIPE; an ignored signal survives exec, a child must not inherit that.
  const auto r = run_process({"sh", "-c", "kill -PIPE $$; echo survived"}, "", {});
  EXPECT_EQ(r.output, "");
  EXPECT_EQ(r.exit_code, -1);
  EXPECT_EQ(r.error, "ended by signal 13");
}

TEST(subprocess, DescriptorsDoNotLeak) {
  const int fd = ::open("/dev/null", O_RDONLY);  // deliberately without O_CLOEXEC
  ASSERT_GE(fd, 3);
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  const auto r = run_process({"sh", "-c", "if [ -e " + path + " ]; then echo leaked; else echo closed; fi"}, "", {});
  ::close(fd);
  EXPECT_EQ(r.output, "closed\n");
}

TEST(subprocess, StandardErrorCapturedDiscardedOrToAFile) {
  SubprocessOptions merged;
  merged.err = {ChildStream::capture};
  EXPECT_EQ(run_process({"sh", "-c", "echo out; echo err >&2"}, "", merged).output, "out\nerr\n");
  EXPECT_EQ(run_process({"sh", "-c", "echo out; echo err >&2"}, "", {}).output, "out\n");

  pcdgen::TemporaryDirectory dir("subprocess-test");
  const std::string log = dir.file("log");
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0600);
  SubprocessOptions to_file;
  to_file.out = {ChildStream::file, fd};
  to_file.err = {ChildStream::file, fd};
  const auto r = run_process({"sh", "-c", "echo out; echo err >&2"}, "", to_file);
  ::close(fd);
  EXPECT_EQ(r.output, "");
  EXPECT_EQ(pcdgen::read_file(log), "out\nerr\n");
}

TEST(subprocess, InputReachesTheChild) { EXPECT_EQ(run_process({"cat"}, "a\nb\n", {}).output, "a\nb\n"); }

TEST(subprocess, TimeLimitStopsAChildWithInheritedOutput) {
  SubprocessOptions options;
  options.limits = {0.3, 0};
  options.out = {ChildStream::inherit};
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_process({"sleep", "30"}, "", options);
  EXPECT_TRUE(r.timed_out);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

TEST(subprocess, MissingProgramDoesNotStart) {
  const auto r = run_process({"pcdgen-no-such-program"}, "", {});
  EXPECT_FALSE(r.started);
  EXPECT_NE(r.error.find("No such file"), std::string::npos) << r.error;
}

TEST(subprocess, ExecutableDescriptorRunsThatFileNotArgvZero) {
  const int fd = ::open("/bin/echo", O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  SubprocessOptions options;
  options.executable_fd = fd;
  const auto r = run_process({"pcdgen-no-such-program", "hi"}, "", options);
  ::close(fd);
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.output, "hi\n");
}

TEST(subprocess, ExecutableDescriptorNeverRunsAScript) {
  pcdgen::TemporaryDirectory dir("subprocess-test");
  const std::string script = dir.file("script"), marker = dir.file("PWNED");
  std::ofstream(script) << "#!/bin/sh\ntouch '" << marker << "'\n";
  ::chmod(script.c_str(), 0755);
  const int fd = ::open(script.c_str(), O_RDONLY | O_CLOEXEC);
  SubprocessOptions options;
  options.executable_fd = fd;
  const auto r = run_process({script}, "", options);
  ::close(fd);
  EXPECT_FALSE(r.started);
  EXPECT_NE(::access(marker.c_str(), F_OK), 0) << "the script ran";
}

}  // namespace
