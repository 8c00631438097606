// Determinism by construction: the whole pipeline run twice in one process gives the same bytes.
// The second run creates its symbols afresh (new serial numbers, so GiNaC hashes, and orders
// terms, differently from the first): every report, message and emitted file must not notice.
// (Separate processes with address-space randomisation: tests/cli/determinism_cli_test.sh.)
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>

#include "analysis/controllability.hpp"
#include "analysis/controller_plan.hpp"
#include "analysis/decomposition.hpp"
#include "analysis/excitation.hpp"
#include "analysis/front_half.hpp"
#include "design/design.hpp"
#include "emit/system_emitter.hpp"
#include "report/design_report.hpp"
#include "report/json_report.hpp"
#include "report/markdown_report.hpp"

namespace pcdgen {
namespace {

// Every output of analyze (Markdown and JSON, with the design) and generate, by name.
std::map<std::string, std::string> run_pipeline(const std::string& spec_path, bool with_control) {
  std::map<std::string, std::string> out;
  // As analyze does: the control terms derived for the design only.
  const FrontHalf front = front_half(spec_path, FrontHalfOptions::analysis());
  const Model& model = front.model;
  const Decomposition& d = front.decomposition;
  const Controllability controllability = analyse_controllability(model, d, ZeroSetOptions{});
  const Excitation excitation = analyse_excitation(model, d);
  out["analysis.md"] =
      analysis_markdown(model, d, "hash") + controllability_markdown(model, d, controllability, excitation);
  nlohmann::json json = analysis_json(model, d, "hash");
  json["controllability"] = controllability_json(controllability, excitation, d.beta_zero());
  if (with_control) {
    const ControlTerms terms = derive_control_terms(model, d);
    DesignOptions options;
    options.starts = 2;
    const Design design = design_system(model, d, terms, options);
    out["design.md"] = design_markdown(model, design);
    json["design"] = design_json(model, design);
    // No thresholds (no Ipopt here): the emission still reads every other part of the plan.
    const ControllerPlan plan = plan_controllers(model, d, terms, no_separation);
    for (const auto& [path, text] : emit_system(model, d, plan, EmitOptions{"spec.yaml", "hash", EmitChoices{}}))
      out["generated/" + path] = text;
  }
  out["analysis.json"] = json.dump(2);
  return out;
}

// The first line where two texts part, to say in a failure what differs.
std::string first_difference(const std::string& a, const std::string& b) {
  std::size_t line = 1, start = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i] != b[i]) {
      const auto end_of = [&](const std::string& t) { return t.substr(start, t.find('\n', start) - start); };
      return "line " + std::to_string(line) + ": \"" + end_of(a) + "\" then \"" + end_of(b) + "\"";
    }
    if (a[i] == '\n') ++line, start = i + 1;
  }
  return "one text is a prefix of the other";
}

void expect_same_twice(const std::string& spec, bool with_control) {
  const std::string path = std::string(PCDGEN_SOURCE_DIR) + "/" + spec;
  const auto first = run_pipeline(path, with_control);
  const auto second = run_pipeline(path, with_control);
  ASSERT_EQ(first.size(), second.size());
  for (const auto& [name, text] : first) {
    ASSERT_TRUE(second.count(name)) << name;
    EXPECT_FALSE(text.empty()) << name;
    EXPECT_TRUE(text == second.at(name)) << spec << ": " << name << " differs between two runs in one process, at "
                                         << first_difference(text, second.at(name));
  }
}

TEST(Determinism, HoppingRobotTwiceInOneProcess) { expect_same_twice("systems/hopping_robot.yaml", true); }

TEST(Determinism, VerticalCoinTwiceInOneProcess) { expect_same_twice("systems/vertical_coin.yaml", true); }

TEST(Determinism, SingularSetsTwiceInOneProcess) {
  expect_same_twice("tests/analysis/specs/new_systems/radial_row_2d.yaml", false);
  expect_same_twice("tests/analysis/specs/new_systems/curve_and_point_drop.yaml", false);
}

}  // namespace
}  // namespace pcdgen
