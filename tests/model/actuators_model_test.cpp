// actuation.actuators through the reader and the model builder: values per input, ideal
// defaults, and the multi-agent rule (a declared input name applies to every agent, an indexed
// one to one agent and replaces the declared entry there).
#include <gtest/gtest.h>

#include <cmath>

#include "model/build_model.hpp"
#include "spec/spec_reader.hpp"

namespace {

const char* kTwoWmrs = R"(system: wmr_pair
parameters: {m: 1.0, Ic: 0.1, rw: 0.05, c: 0.2}
coordinates: {s: [x, y], r: [theta]}
kinetic_energy: m/2*(dx^2 + dy^2) + Ic/2*dtheta^2
constraints: [sin(theta)*dx - cos(theta)*dy]
actuation:
  inputs: [u_right, u_left]
  tau: {x: cos(theta)*(u_right + u_left)/rw, y: sin(theta)*(u_right + u_left)/rw, theta: c*(u_right - u_left)/rw}
  actuators:
    u_right: {torque_limit: 1.5, gear_ratio: 51, stall_torque: 0.05, no_load_speed: 700, lag: 0.005, delay: 1}
    u_left2: {torque_limit: 0.5}
agents: {count: 2}
)";

TEST(actuators_model, DeclaredNamesApplyToEveryAgentIndexedNamesToOne) {
  const pcdgen::Model model = pcdgen::build_model(pcdgen::read_spec_text(kTwoWmrs, "pair.yaml"));
  ASSERT_EQ(model.inputs.size(), 4u);  // u_right1, u_left1, u_right2, u_left2
  ASSERT_EQ(model.actuators.size(), 4u);
  for (int k : {0, 2}) {
    const pcdgen::ActuatorSetup& a = model.actuators[k];
    EXPECT_EQ(model.inputs[k].name.substr(0, 7), "u_right");
    EXPECT_TRUE(a.given);
    EXPECT_EQ(a.actuator.torque_limit, 1.5);
    EXPECT_EQ(a.actuator.gear_ratio, 51);
    EXPECT_EQ(a.actuator.stall_torque, 0.05);
    EXPECT_EQ(a.actuator.no_load_speed, 700);
    EXPECT_EQ(a.actuator.lag, 0.005);
    EXPECT_EQ(a.actuator.delay, 1);
  }
  EXPECT_FALSE(model.actuators[1].given);  // u_left1: ideal
  EXPECT_TRUE(std::isinf(model.actuators[1].actuator.torque_limit));
  EXPECT_EQ(model.actuators[1].actuator.gear_ratio, 1);
  EXPECT_EQ(model.actuators[3].actuator.torque_limit, 0.5);  // u_left2
  EXPECT_TRUE(std::isinf(model.actuators[3].actuator.stall_torque));
}

TEST(actuators_model, AbsentBlockGivesIdealActuators) {
  std::string text = kTwoWmrs;
  text.erase(text.find("  actuators:"), text.find("agents:") - text.find("  actuators:"));
  const pcdgen::Model model = pcdgen::build_model(pcdgen::read_spec_text(text, "pair.yaml"));
  ASSERT_EQ(model.actuators.size(), 4u);
  for (const auto& a : model.actuators) {
    EXPECT_FALSE(a.given);
    EXPECT_TRUE(std::isinf(a.actuator.torque_limit) && std::isinf(a.actuator.stall_torque) &&
                std::isinf(a.actuator.no_load_speed));
    EXPECT_EQ(a.actuator.lag, 0);
    EXPECT_EQ(a.actuator.delay, 0);
  }
}

TEST(actuators_model, IndexedNameBeyondTheAgentsIsNotAnInput) {
  std::string text = kTwoWmrs;
  text.replace(text.find("u_left2:"), 8, "u_left3:");
  try {
    pcdgen::build_model(pcdgen::read_spec_text(text, "pair.yaml"));
    FAIL() << "u_left3 accepted with 2 agents";
  } catch (const pcdgen::SpecErrors& e) {
    ASSERT_EQ(e.errors().size(), 1u) << e.what();
    EXPECT_EQ(e.errors()[0].where().str(), "pair.yaml:11:5");
    EXPECT_EQ(e.errors()[0].message(), "actuation.actuators: 'u_left3' is not an input (inputs: u_right, u_left)");
  }
}

}  // namespace
