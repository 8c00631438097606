// The emit stage in-process, as `pcdgen generate` runs it (cli/pipeline.cpp is compiled into this
// test: read, build the model, decompose, derive the control terms, emit): the files of a small
// system are rendered in memory and compared byte for byte with tests/emit/golden/<system>/.
// An intended change of the emitted code updates them with PCDGEN_UPDATE_GOLDEN=1 (docs/testing.md).
#include <gtest/gtest.h>

#include <string>

#include "cli/pipeline.hpp"
#include "support/golden.hpp"

namespace pcdgen {
namespace {

// The emitted files of one spec of tests/emit/specs/, by path below "<system>/".
test::RenderedFiles emitted_files_of(const std::string& spec_name, const std::string& system) {
  const cli::Generated g = cli::generate_system(std::string(PCDGEN_SOURCE_DIR) + "/tests/emit/specs/" + spec_name);
  EXPECT_EQ(g.model.system, system);
  test::RenderedFiles files;
  for (const auto& [path, text] : g.files) {
    EXPECT_EQ(path.rfind(system + "/", 0), 0u) << path << " is not under " << system << "/";
    files[path.substr(system.size() + 1)] = text;
  }
  return files;
}

TEST(EmittedFilesGolden, CoinWithActuatorsAndGivenThresholds) {
  const test::RenderedFiles files = emitted_files_of("golden_coin.yaml", "golden_coin");
  ASSERT_FALSE(files.empty());
  test::expect_matches_golden(files, std::string(PCDGEN_SOURCE_DIR) + "/tests/emit/golden/golden_coin");
}

}  // namespace
}  // namespace pcdgen
