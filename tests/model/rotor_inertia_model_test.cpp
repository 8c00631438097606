// actuation.actuators' rotor_inertia through the model builder (model/build_setup.cpp): the rotor of
// input i turns at G·ωi, ωi = biᵀq̇ (bi = ∂τ/∂ui), so J_r·G²·bi·biᵀ is added to M. Checked against
// closed forms written here: a free wheel's acceleration under a constant torque shrinks by exactly
// J/(J + J_r·G²), and a differential drive's two wheel columns give the inertia they must.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "model/build_model.hpp"
#include "spec/diagnostic.hpp"
#include "spec/spec_reader.hpp"

namespace {

// M's entry at the parameters' values and the given coordinate values.
double entry(const pcdgen::Model& model, unsigned i, unsigned j, const GiNaC::exmap& at = {}) {
  const GiNaC::ex e = model.M(i, j).subs(model.parameter_values()).subs(at).evalf();
  return GiNaC::ex_to<GiNaC::numeric>(e).to_double();
}

unsigned coordinate(const pcdgen::Model& model, const std::string& name) {
  for (unsigned i = 0; i < model.s.size(); ++i)
    if (model.s[i].name == name) return i;
  for (unsigned i = 0; i < model.r.size(); ++i)
    if (model.r[i].name == name) return static_cast<unsigned>(model.s.size()) + i;
  throw std::runtime_error("no coordinate " + name);
}

// A wheel on a free axle (phi) beside a cart (x): no constraint, so a constant torque u on phi
// accelerates it at u / M[phi, phi].
std::string spinner(const std::string& actuator) {
  return "system: spinner\n"
         "parameters: {m: 1.5, J: 0.002}\n"
         "coordinates: {s: [x], r: [phi]}\n"
         "kinetic_energy: m/2*dx^2 + J/2*dphi^2\n"
         "constraints: []\n"
         "actuation:\n"
         "  inputs: [u]\n"
         "  tau: {phi: u}\n"
         "  actuators:\n"
         "    u: " +
         actuator + "\n";
}

TEST(rotor_inertia_model, FreeSpinAccelerationShrinksByJOverJPlusReflected) {
  const double J = 0.002, Jr = 3.3e-6, G = 30, u = 0.4;
  const pcdgen::Model plain = pcdgen::build_model(pcdgen::read_spec_text(spinner("{gear_ratio: 30}"), "s.yaml"));
  const pcdgen::Model rotor =
      pcdgen::build_model(pcdgen::read_spec_text(spinner("{gear_ratio: 30, rotor_inertia: 3.3e-6}"), "s.yaml"));
  const unsigned phi = coordinate(plain, "phi"), x = coordinate(plain, "x");
  const double a_plain = u / entry(plain, phi, phi), a_rotor = u / entry(rotor, phi, phi);
  EXPECT_DOUBLE_EQ(a_plain, u / J);
  EXPECT_NEAR(a_rotor / a_plain, J / (J + Jr * G * G), 1e-15);
  // The cart does not feel the rotor (b has no x entry) and nothing couples to it.
  EXPECT_DOUBLE_EQ(entry(rotor, x, x), 1.5);
  EXPECT_EQ(entry(rotor, x, phi), 0.0);
}

// Two differential-drive robots (wheel torques entering x, y and θ through 1/rw): per robot and
// wheel b = [cos θ, sin θ, ±c]/rw, so M gains J_r·G²·b·bᵀ per wheel, with the agent's own G.
const char* kPair = R"(system: wmr_pair
parameters: {m: 1.0, Ic: 0.1, rw: 0.05, c: 0.2}
coordinates: {s: [x, y], r: [theta]}
kinetic_energy: m/2*(dx^2 + dy^2) + Ic/2*dtheta^2
constraints: [sin(theta)*dx - cos(theta)*dy]
actuation:
  inputs: [u_right, u_left]
  tau: {x: cos(theta)*(u_right + u_left)/rw, y: sin(theta)*(u_right + u_left)/rw, theta: c*(u_right - u_left)/rw}
  actuators:
    u_right: {gear_ratio: 18, stall_torque: 0.05ROTOR}
    u_left: {gear_ratio: 18, stall_torque: 0.05ROTOR}
    u_right2: {gear_ratio: 51, stall_torque: 0.05ROTOR}
    u_left2: {gear_ratio: 51, stall_torque: 0.05ROTOR}
agents: {count: 2}
)";

std::string pair(const std::string& rotor) {
  std::string text = kPair;
  for (std::size_t at; (at = text.find("ROTOR")) != std::string::npos;) text.replace(at, 5, rotor);
  return text;
}

TEST(rotor_inertia_model, DifferentialDriveGainsTheWheelsReflectedInertia) {
  const double Jr = 1e-6, rw = 0.05, c = 0.2;
  const pcdgen::Model plain = pcdgen::build_model(pcdgen::read_spec_text(pair(""), "pair.yaml"));
  const pcdgen::Model rotor = pcdgen::build_model(pcdgen::read_spec_text(pair(", rotor_inertia: 1e-6"), "pair.yaml"));
  ASSERT_EQ(rotor.n(), 6u);
  for (int agent : {1, 2}) {
    const double G = agent == 1 ? 18 : 51;
    const std::string k = std::to_string(agent);
    const unsigned q[3] = {coordinate(rotor, "x" + k), coordinate(rotor, "y" + k), coordinate(rotor, "theta" + k)};
    for (const double theta : {0.0, 0.7, -2.3}) {
      const GiNaC::exmap at = {{rotor.r[q[2] - rotor.s.size()].symbol, theta}};
      const GiNaC::exmap at_plain = {{plain.r[q[2] - plain.s.size()].symbol, theta}};
      double expected[3][3] = {};
      for (const double side : {1.0, -1.0}) {
        const double b[3] = {std::cos(theta) / rw, std::sin(theta) / rw, side * c / rw};
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) expected[i][j] += Jr * G * G * b[i] * b[j];
      }
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          EXPECT_NEAR(entry(rotor, q[i], q[j], at) - entry(plain, q[i], q[j], at_plain), expected[i][j], 1e-12)
              << "agent " << agent << " M[" << i << "," << j << "] at theta = " << theta;
    }
  }
  // No coupling between the agents.
  EXPECT_EQ(entry(rotor, coordinate(rotor, "x1"), coordinate(rotor, "x2")), 0.0);
}

TEST(rotor_inertia_model, AColumnThatDependsOnSIsRefusedAtTheInput) {
  std::string text = spinner("{gear_ratio: 30, rotor_inertia: 1e-6}");
  text.replace(text.find("tau: {phi: u}"), 13, "tau: {phi: u*cos(x)}");
  try {
    (void)pcdgen::build_model(pcdgen::read_spec_text(text, "s.yaml"));
    FAIL() << "no error";
  } catch (const pcdgen::SpecErrors& e) {
    ASSERT_EQ(e.errors().size(), 1u);
    const std::string what = e.errors()[0].what();
    EXPECT_NE(what.find("s.yaml:10:5: error: actuation.actuators.u: rotor_inertia"), std::string::npos) << what;
    EXPECT_NE(what.find("depends on the constrained coordinate x"), std::string::npos) << what;
  }
}

}  // namespace
