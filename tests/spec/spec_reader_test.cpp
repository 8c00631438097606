// The spec stage on a valid file: what the reader keeps of systems/vertical_coin.yaml (names,
// numbers and expression texts with their source locations, nothing symbolic), and that a file
// and the same bytes from memory read alike. Malformed specs: tests/bad_input.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "io/content_hash.hpp"
#include "spec/spec_reader.hpp"
#include "support/golden.hpp"

namespace pcdgen {
namespace {

const std::string kCoin = std::string(PCDGEN_SOURCE_DIR) + "/systems/vertical_coin.yaml";

// The 1-based line of the file that is exactly `text`, read here rather than written into the test,
// so that a comment added to the spec does not move the expectation.
int line_of(const std::string& path, const std::string& text) {
  std::ifstream in(path);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number)
    if (line == text) return number;
  return -1;
}

TEST(SpecReader, KeepsNamesNumbersAndExpressionTextsOfTheCoin) {
  const Spec spec = read_spec_file(kCoin);
  EXPECT_EQ(spec.file, kCoin);
  EXPECT_EQ(spec.system.text, "vertical_coin");
  ASSERT_EQ(spec.parameters.size(), 4u);
  EXPECT_EQ(spec.parameters[0].name.text, "m");
  EXPECT_EQ(spec.parameters[0].value, 2.0);
  EXPECT_EQ(spec.parameters[0].unit, "kg");
  EXPECT_EQ(spec.parameters[0].description, "mass");
  EXPECT_EQ(spec.parameters[3].name.text, "rho");
  ASSERT_EQ(spec.s.size(), 3u);
  ASSERT_EQ(spec.r.size(), 1u);
  EXPECT_EQ(spec.s[2].text, "phi");
  EXPECT_EQ(spec.r[0].text, "theta");
  ASSERT_EQ(spec.constraints.size(), 2u);
  EXPECT_EQ(spec.constraints[1].text, "dy - rho*sin(theta)*dphi");
  EXPECT_EQ(spec.constraints[1].where.line, line_of(kCoin, "  - dy - rho*sin(theta)*dphi"));
  EXPECT_EQ(spec.constraints[1].where.column, 5);
  // The units block in file order; theta (an angle) is left to the model.
  ASSERT_EQ(spec.units.size(), 5u);
  EXPECT_EQ(spec.units[0].name.text, "x");
  EXPECT_EQ(spec.units[0].unit, "m");
  EXPECT_EQ(spec.units[3].name.text, "u_roll");
  EXPECT_EQ(spec.units[3].unit, "N m");
  ASSERT_EQ(spec.actuation.inputs.size(), 2u);
  EXPECT_EQ(spec.actuation.inputs[1].text, "u_steer");
  ASSERT_EQ(spec.actuation.actuators.size(), 2u);
  for (const ActuatorSpec& a : spec.actuation.actuators) {
    EXPECT_EQ(a.actuator.value.torque_limit, 20.0) << a.input.text;
    EXPECT_TRUE(a.actuator.has("torque_limit")) << a.input.text;
    EXPECT_FALSE(a.actuator.has("gear_ratio")) << a.input.text;                     // absent keys are not given
    EXPECT_EQ(a.actuator.value.gear_ratio, Actuator{}.gear_ratio) << a.input.text;  // and keep the default
  }
}

// The traction block: μ, each contact's N and force texts with their locations, a contact's own μ,
// and a force given as one expression or as components.
TEST(SpecReader, KeepsTheTractionBlock) {
  const std::string text =
      "system: rover\n"
      "coordinates: {s: [x], r: [theta]}\n"
      "kinetic_energy: dx^2 + dtheta^2\n"
      "constraints: []\n"
      "traction:\n"
      "  mu: 0.8\n"
      "  contacts:\n"
      "    right: {normal: m*9.81/2, force: [u_right/rw, lambda1/2]}\n"
      "    left: {normal: m*9.81/2, force: u_left/rw, mu: 0.5}\n";
  const Spec spec = read_spec_text(text, "t.yaml");
  ASSERT_TRUE(spec.traction.present);
  EXPECT_EQ(spec.traction.mu, 0.8);
  ASSERT_EQ(spec.traction.contacts.size(), 2u);
  const TractionContact& right = spec.traction.contacts[0];
  EXPECT_EQ(right.name.text, "right");
  EXPECT_EQ(right.normal.text, "m*9.81/2");
  EXPECT_EQ(right.normal.where.line, 8);
  EXPECT_EQ(right.normal.where.column, 21);
  ASSERT_EQ(right.force.size(), 2u);
  EXPECT_EQ(right.force[1].text, "lambda1/2");
  EXPECT_EQ(right.force[1].where.column, 51);
  EXPECT_FALSE(right.mu.has_value());
  const TractionContact& left = spec.traction.contacts[1];
  ASSERT_EQ(left.force.size(), 1u);
  EXPECT_EQ(left.force[0].text, "u_left/rw");
  ASSERT_TRUE(left.mu.has_value());
  EXPECT_EQ(*left.mu, 0.5);
  EXPECT_FALSE(read_spec_text(text.substr(0, text.find("traction:")), "t.yaml").traction.present);
}

TEST(SpecReader, AFileAndItsBytesReadAlike) {
  const std::string bytes = test::read_whole_file(kCoin);
  const Spec from_file = read_spec_file(kCoin);
  const Spec from_text = read_spec_text(bytes, "coin.yaml");
  EXPECT_EQ(from_file.source, bytes);
  EXPECT_EQ(from_file.content_hash, content_hash(bytes));
  EXPECT_EQ(from_text.content_hash, from_file.content_hash);
  EXPECT_EQ(from_text.file, "coin.yaml");
  EXPECT_EQ(from_text.constraints[0].where.str(),
            "coin.yaml:" + std::to_string(line_of(kCoin, "  - dx - rho*cos(theta)*dphi")) + ":5");
}

}  // namespace
}  // namespace pcdgen
