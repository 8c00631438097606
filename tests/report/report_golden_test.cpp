// The report stage in-process: the JSON and Markdown reports of a small system, rendered as
// `pcdgen analyze` renders them, compared byte for byte with tests/report/golden/<system>/.
// An intended change of the reports updates them with PCDGEN_UPDATE_GOLDEN=1 (docs/testing.md).
#include <gtest/gtest.h>

#include "report/analyze_in_process.hpp"
#include "support/golden.hpp"

namespace pcdgen {
namespace {

TEST(ReportGolden, JsonAndMarkdownOfTheGoldenSystem) {
  const test::Reports r = test::analyze_in_process("tests/report/specs/golden_hopper.yaml");
  ASSERT_EQ(r.json.at("system"), "golden_hopper");
  test::expect_matches_golden({{"golden_hopper.json", r.json_text}, {"golden_hopper.md", r.markdown}},
                              std::string(PCDGEN_SOURCE_DIR) + "/tests/report/golden/golden_hopper");
}

}  // namespace
}  // namespace pcdgen
