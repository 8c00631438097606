// The gnuplot script of `pcdgen simulate`: the input panel names the commanded and applied
// columns, and no text reaches gnuplot unquoted (a quote or a newline in a path or title cannot
// end a string or a command).
#include <gtest/gtest.h>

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

TEST(plot_script, WithoutInputsTheLayoutIsTwoByTwo) {
  pcdgen::PlotRequest r = request();
  r.input_names.clear();
  const std::string script = pcdgen::gnuplot_script(r);
  EXPECT_NE(script.find("set multiplot layout 2,2"), std::string::npos);
  EXPECT_EQ(script.find("u_cmd_"), std::string::npos);
}

TEST(plot_script, QuotesAndNewlinesAreEscaped) {
  pcdgen::PlotRequest r = request();
  r.csv = "it's.csv";
  r.title = "a'b\nsystem('rm -rf x')";
  const std::string script = pcdgen::gnuplot_script(r);
  EXPECT_NE(script.find("'it''s.csv'"), std::string::npos);
  EXPECT_NE(script.find("title 'a''b?system(''rm -rf x'')'"), std::string::npos);
  EXPECT_EQ(script.find("it's"), std::string::npos);
}

}  // namespace
