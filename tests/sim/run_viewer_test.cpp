// The run viewer's page (generator/sim/run_viewer.hpp) without a browser: which coordinates are
// planar poses, the JSON that cannot end its script block, and a hostile description and
// controller title kept as data. tests/python/viewer_test.py runs the page in Chromium.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "sim/run_viewer.hpp"

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(run_viewer, PlanarPosesByName) {
  const auto coin = pcdgen::planar_poses({"x", "y", "phi", "theta"});
  ASSERT_EQ(coin.size(), 1U);
  EXPECT_EQ(coin[0].x, 0U);
  EXPECT_EQ(coin[0].y, 1U);
  EXPECT_EQ(coin[0].heading, 3);
  const auto formation = pcdgen::planar_poses({"x1", "y1", "x2", "y2", "theta1", "theta2"});
  ASSERT_EQ(formation.size(), 2U);
  EXPECT_EQ(formation[1].x, 2U);
  EXPECT_EQ(formation[1].y, 3U);
  EXPECT_EQ(formation[1].heading, 5);
  EXPECT_TRUE(pcdgen::planar_poses({"theta_b", "theta_l", "l"}).empty()) << "the hopping robot";
  EXPECT_TRUE(pcdgen::planar_poses({"x", "y2", "theta"}).empty()) << "suffixes must match";
  const auto headless = pcdgen::planar_poses({"x", "y"});
  ASSERT_EQ(headless.size(), 1U);
  EXPECT_EQ(headless[0].heading, -1);
}

TEST(run_viewer, ScriptSafeJsonCannotCloseItsBlock) {
  const nlohmann::json j = {{"a", "</script><script>alert(1)</script>"}, {"b", "<!-- & -->"}};
  const std::string safe = pcdgen::script_safe_json(j.dump());
  for (const char* bad : {"<", ">", "&"}) EXPECT_EQ(safe.find(bad), std::string::npos) << bad;
  EXPECT_EQ(nlohmann::json::parse(safe), j) << "still the same JSON";
}

TEST(run_viewer, HostileTextStaysData) {
  pcdgen::RunViewerRequest r;
  r.system = "coin";
  r.description = "</script><script>alert(1)</script><!-- \xe2\x80\xa8 \xff";
  r.controller_title = "</SCRIPT >";
  r.s_names = {"x", "y"};
  r.r_names = {"theta"};
  r.input_names = {"u"};
  const std::string csv = "t,x,y,theta,phi_s,sigma,u,u_cmd_u\n0,1,2,0.5,3,0,0.1,0.2\n0.1,1.5,2.5,0.6,2,1,0.3,0.4\n";
  const std::string page = pcdgen::run_viewer_html(r, csv);
  EXPECT_EQ(count(page, "</script"), 2U);
  EXPECT_EQ(count(page, "</SCRIPT"), 0U);
  const std::size_t open = page.find("id=\"run-data\">"), close = page.find("</script>", open);
  ASSERT_NE(open, std::string::npos);
  const nlohmann::json run = nlohmann::json::parse(page.substr(open + 14, close - open - 14));
  EXPECT_EQ(run["controller"], "</SCRIPT >");
  EXPECT_EQ(run["description"].get<std::string>().rfind("</script><script>alert(1)</script><!-- \xe2\x80\xa8 ", 0), 0U);
  EXPECT_EQ(run["t"], nlohmann::json::array({0, 0.1}));
  EXPECT_EQ(run["switches"], nlohmann::json::array({0.1})) << "sigma changed at t = 0.1";
  EXPECT_EQ(run["robots"][0]["heading"], nlohmann::json::array({0.5, 0.6}));
}

TEST(run_viewer, MissingColumnIsAnError) {
  pcdgen::RunViewerRequest r;
  r.s_names = {"x"};
  EXPECT_THROW(pcdgen::run_viewer_html(r, "t,phi_s,sigma\n0,1,0\n"), std::runtime_error);
}

}  // namespace
