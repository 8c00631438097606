// Progress on standard error (generator/sim/progress.hpp) when it is not a terminal: two plain
// lines per step, no carriage return or escape; "stopped after" when an exception unwinds it;
// nothing when quiet. Standard error is a file here, as in a CI log.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "io/temporary_directory.hpp"
#include "io/text.hpp"
#include "sim/progress.hpp"

namespace {

// What `body` writes to standard error, with standard error a file.
template <class Body>
std::string stderr_of(Body body) {
  pcdgen::TemporaryDirectory work("progress-test");
  const std::string path = work.file("err.txt");
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  std::FILE* file = std::fopen(path.c_str(), "w");
  ::dup2(::fileno(file), STDERR_FILENO);
  body();
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::fclose(file);
  return pcdgen::read_file(path).value_or("");
}

TEST(progress, PlainLinesWhenNotATerminal) {
  const std::string text = stderr_of([] { const pcdgen::Progress p("compiling", false); });
  EXPECT_EQ(text.rfind("pcdgen: compiling…\npcdgen: compiling: done in ", 0), 0U) << text;
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_EQ(text.find('\033'), std::string::npos);
}

TEST(progress, StoppedWhenAnExceptionUnwinds) {
  const std::string text = stderr_of([] {
    try {
      const pcdgen::Progress p("plotting", false);
      throw std::runtime_error("x");
    } catch (const std::runtime_error&) {
    }
  });
  EXPECT_NE(text.find("pcdgen: plotting: stopped after "), std::string::npos) << text;
}

TEST(progress, QuietIsSilent) {
  EXPECT_EQ(stderr_of([] { const pcdgen::Progress p("compiling", true); }), "");
}

}  // namespace
