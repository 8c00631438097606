// The decimation of a simulation's CSV (generator/sim/decimation.hpp): the viewer's frame rule
// against its closed form, and the plots' min/max buckets keeping a one-sample spike, a saturated
// stretch, the first and the last time, on CSVs generated here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "sim/decimation.hpp"

namespace {

std::string csv_with(std::size_t rows, const std::function<std::string(std::size_t)>& row) {
  std::string text = "t,a,b\n";
  for (std::size_t i = 0; i < rows; ++i) text += row(i) + "\n";
  return text;
}

std::vector<std::vector<double>> parsed(const std::string& text) {
  std::vector<std::vector<double>> out;
  pcdgen::for_each_csv_row(text, 3, [&](std::size_t, const std::vector<double>& v) { out.push_back(v); });
  return out;
}

TEST(decimation, FramesFollowTheStatedRule) {
  for (const std::size_t rows : {1UL, 2UL, 1999UL, 2000UL, 2001UL, 4000UL, 4001UL, 10001UL, 123457UL}) {
    // The rule written out: every ceil(rows / 2000)-th row, and the last one.
    const std::size_t stride = rows <= 2000 ? 1 : (rows + 1999) / 2000;
    std::vector<std::size_t> expected;
    for (std::size_t k = 0; k * stride < rows; ++k) expected.push_back(k * stride);
    if (expected.back() != rows - 1) expected.push_back(rows - 1);
    const std::vector<std::size_t> frames = pcdgen::frame_rows(rows, 2000);
    EXPECT_EQ(frames, expected) << rows;
    EXPECT_LE(frames.size(), 2001U) << rows;
    EXPECT_EQ(frames.front(), 0U);
    EXPECT_EQ(frames.back(), rows - 1);
  }
}

TEST(decimation, PlotKeepsASpikeSaturationAndTheEnds) {
  const std::size_t rows = 100003, spike = 54321;
  const std::string text = csv_with(rows, [&](std::size_t i) {
    const double t = 1e-3 * static_cast<double>(i);
    const double a = i == spike ? 1e3 : std::sin(t);          // one sample's spike
    const double b = i >= 70000 && i < 70400 ? -5 : 0.1 * t;  // a saturated stretch
    return std::to_string(t) + "," + std::to_string(a) + "," + std::to_string(b);
  });
  std::size_t stride = 0;
  const std::string plotted = pcdgen::min_max_decimated_csv(text, 2000, stride);
  EXPECT_EQ(stride, (rows + 1999) / 2000);
  const auto all = parsed(text), some = parsed(plotted);
  EXPECT_LE(some.size(), 2 * 2000U + 2);
  double a_max = -1e300, b_min = 1e300, a_min = 1e300;
  for (const auto& v : some) {
    a_max = std::max(a_max, v[1]);
    a_min = std::min(a_min, v[1]);
    b_min = std::min(b_min, v[2]);
  }
  double a_min_all = 1e300;
  for (const auto& v : all) a_min_all = std::min(a_min_all, v[1]);
  EXPECT_EQ(a_max, 1e3) << "the spike is on the plotted curve";
  EXPECT_EQ(a_min, a_min_all);
  EXPECT_EQ(b_min, -5);
  EXPECT_EQ(some.front()[0], all.front()[0]);
  EXPECT_EQ(some.back()[0], all.back()[0]);
  for (std::size_t i = 1; i < some.size(); ++i) EXPECT_LE(some[i - 1][0], some[i][0]) << "time runs forward";
}

TEST(decimation, SmallCsvIsPlottedUnchanged) {
  const std::string text = csv_with(4000, [](std::size_t i) { return std::to_string(i) + ",1,2"; });
  std::size_t stride = 0;
  EXPECT_EQ(pcdgen::min_max_decimated_csv(text, 2000, stride), text);
  EXPECT_EQ(stride, 1U);
}

TEST(decimation, MalformedRowsAreNamed) {
  std::size_t stride = 0;
  try {
    pcdgen::min_max_decimated_csv(csv_with(5000, [](std::size_t i) { return i == 17 ? "1,x,2" : "1,2,3"; }), 2000,
                                  stride);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("row 18"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parsed("t,a,b\n1,2\n"), std::runtime_error);
  EXPECT_THROW(parsed("t,a,b\n1,2,3,4\n"), std::runtime_error);
}

}  // namespace
