// The gnuplot figure of `pcdgen simulate`: the input panel names the commanded and applied
// columns; paths and the title reach gnuplot only as -c arguments, never as script text; and
// gnuplot itself, run on hostile file names and titles, draws the PNG and runs no command.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "io/temporary_directory.hpp"
#include "sim/plot.hpp"

namespace {

pcdgen::PlotRequest request() {
  pcdgen::PlotRequest r;
  r.csv = "out/coin-pbvc.csv";
  r.png = "out/coin-pbvc.png";
  r.title = "coin - PBVC";
  r.s_names = {"x", "y", "phi"};
  r.r_names = {"theta"};
  r.input_names = {"u_roll", "u_steer"};
  return r;
}

TEST(plot_script, InputPanelShowsCommandedAndApplied) {
  const std::string script = pcdgen::gnuplot_script(request());
  EXPECT_NE(script.find("set multiplot layout 3,2"), std::string::npos);
  for (const char* column : {"column('u_cmd_u_roll')", "column('u_roll')", "column('u_cmd_u_steer')",
                             "column('u_steer')", "column('omega_u_roll')", "column('omega_u_steer')"})
    EXPECT_NE(script.find(column), std::string::npos) << column;
}

// Every panel's key is outside it (a key inside covered the formation's curves), and a decimated
// CSV is named on the figure with its bucket size.
TEST(plot_script, KeysOutsideAndDecimationStated) {
  pcdgen::PlotRequest r = request();
  r.stride = 21;
  const std::string script = pcdgen::gnuplot_script(r);
  std::size_t plots = 0;
  for (std::size_t at = script.find("\nplot "); at != std::string::npos; at = script.find("\nplot ", at + 1)) {
    ++plots;
    const std::size_t key = script.rfind("set key ", at);
    ASSERT_NE(key, std::string::npos);
    EXPECT_EQ(script.compare(key, 20, "set key outside righ"), 0) << script.substr(key, 40);
  }
  EXPECT_EQ(plots, 6U);
  EXPECT_NE(script.find("min and max of every 21 samples"), std::string::npos);
  r.stride = 1;
  EXPECT_EQ(pcdgen::gnuplot_script(r).find("min and max"), std::string::npos);
}

TEST(plot_script, WithoutInputsTheLayoutIsTwoByTwo) {
  pcdgen::PlotRequest r = request();
  r.input_names.clear();
  const std::string script = pcdgen::gnuplot_script(r);
  EXPECT_NE(script.find("set multiplot layout 2,2"), std::string::npos);
  EXPECT_EQ(script.find("u_cmd_"), std::string::npos);
}

TEST(plot_script, PathsAndTitleAreArgumentsNotScriptText) {
  pcdgen::PlotRequest r = request();
  r.csv = "it's\n`x`.csv";
  r.png = "/abs/o'brien.png";
  r.title = "a'b\nsystem('rm -rf x')";
  const std::string script = pcdgen::gnuplot_script(r);
  EXPECT_NE(script.find("set output ARG2\n"), std::string::npos);
  EXPECT_NE(script.find("title ARG3\n"), std::string::npos);
  EXPECT_NE(script.find("plot ARG1 using 1:2 "), std::string::npos);
  EXPECT_NE(script.find("noenhanced"), std::string::npos);
  for (const char* leaked : {"it's", "o'brien", "system(", "`x`"}) EXPECT_EQ(script.find(leaked), std::string::npos);
  const std::vector<std::string> args = pcdgen::gnuplot_arguments(r, "/w/plot.gp");
  EXPECT_EQ(args, (std::vector<std::string>{"-c", "/w/plot.gp", "./it's\n`x`.csv", "/abs/o'brien.png", r.title}));
}

TEST(plot_script, RelativeNamesCannotBeCommandsOrPipes) {
  pcdgen::PlotRequest r = request();
  r.csv = "<touch PWNED";
  r.png = "|touch PWNED";
  const std::vector<std::string> args = pcdgen::gnuplot_arguments(r, "-");
  EXPECT_EQ(args[1], "./-");
  EXPECT_EQ(args[2], "./<touch PWNED");
  EXPECT_EQ(args[3], "./|touch PWNED");
}

TEST(plot_script, SeriesNamesAreQuotedByGnuplotRules) {
  pcdgen::PlotRequest r = request();
  r.s_names = {"a'b", "c\nd"};
  const std::string script = pcdgen::gnuplot_script(r);
  EXPECT_NE(script.find("title 'a''b'"), std::string::npos);
  EXPECT_NE(script.find("title 'c?d'"), std::string::npos);
}

// gnuplot itself on hostile directory names (absolute and relative) and a hostile title: the PNG
// is drawn, non-empty, and none of the embedded commands ran (no marker file anywhere).
TEST(plot_gnuplot, HostileNamesDrawAndRunNothing) {
  pcdgen::TemporaryDirectory top("plot-test");
  namespace fs = std::filesystem;
  const fs::path before = fs::current_path();
  fs::current_path(top.path());  // a relative `touch PWNED` would land here
  const std::vector<std::string> names = {"o'brien",
                                          "dq\"x",
                                          "nl\nsystem \"touch PWNED\"\nx",
                                          "q'\nsystem('touch PWNED')\n'",
                                          "`touch PWNED`",
                                          "$(touch PWNED)",
                                          "with space",
                                          "-lead",
                                          "<touch PWNED #",
                                          "|touch PWNED #",
                                          "@ARG1; ! touch PWNED",
                                          "back\\slash",
                                          "ünïcødé-路径"};
  std::string error;
  bool skipped = false;
  for (const std::string& name : names) {
    for (const bool absolute : {true, false}) {
      const fs::path dir = absolute ? fs::path(top.path()) / name : fs::path(name);
      fs::create_directories(dir);
      pcdgen::PlotRequest r = request();
      r.csv = (dir / "data.csv").string();
      r.png = (dir / "figure.png").string();
      r.title = name + " {/Symbol a}^2_x";
      std::ofstream(r.csv) << "t,x,y,phi,theta,phi_s,V_s,u_roll,u_steer,u_cmd_u_roll,u_cmd_u_steer,omega_u_roll,"
                              "omega_u_steer\n0,1,1,0,0,2,2,0,0,0,0,0,0\n1,0.5,0.5,0.1,0.2,1,1,1,1,1,1,1,1\n"
                              "2,0.1,0.1,0.2,0.3,0.5,0.5,0,0,0,0,0,0\n";
      const bool ok = pcdgen::run_gnuplot(r, top.path(), error);
      if (!ok && error == "gnuplot is not installed") {
        skipped = true;
        break;
      }
      EXPECT_TRUE(ok) << name << ": " << error;
      EXPECT_TRUE(fs::is_regular_file(r.png) && fs::file_size(r.png) > 0) << name;
    }
  }
  bool marker = false;
  for (const auto& e : fs::recursive_directory_iterator(top.path()))
    if (e.path().filename() == "PWNED") marker = true;
  fs::current_path(before);
  if (skipped) GTEST_SKIP() << "gnuplot is not installed";
  EXPECT_FALSE(marker) << "a command embedded in a name ran";
}

TEST(plot_gnuplot, FailureIsReportedNotClaimed) {
  pcdgen::TemporaryDirectory top("plot-test");
  pcdgen::PlotRequest r = request();
  r.csv = top.file("missing.csv");
  r.png = top.file("figure.png");
  std::string error;
  const bool ok = pcdgen::run_gnuplot(r, top.path(), error);
  if (error == "gnuplot is not installed") GTEST_SKIP() << error;
  EXPECT_FALSE(ok);
  EXPECT_NE(error.find("gnuplot"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << "one line: " << error;
}

}  // namespace
