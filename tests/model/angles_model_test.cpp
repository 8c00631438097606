// Which shape coordinates are angles (compared modulo 2π): declared in coordinates.angles, or
// inferred from 2π-periodic dynamics. Each case states by hand what the spec's dynamics are.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "model/build_model.hpp"
#include "spec/spec_reader.hpp"

namespace {

// A knife edge steered by theta, with a rotor rho that spins freely: rho appears in no entry of
// M, As or τ but its own inertia, which is constant. `extra` adds keys to `coordinates`, `V` a
// potential.
std::vector<bool> angles_of(const std::string& extra, const std::string& V = "") {
  std::string text =
      "system: knife_rotor\nparameters: {m: 1.0, Ih: 0.1, J: 0.05, k: 0.3}\n"
      "coordinates: {s: [x, y], r: [theta, rho]" +
      extra +
      "}\n"
      "kinetic_energy: m/2*(dx^2 + dy^2) + Ih/2*dtheta^2 + J/2*drho^2\n";
  if (!V.empty()) text += "potential_energy: " + V + "\n";
  text +=
      "constraints: [sin(theta)*dx - cos(theta)*dy]\n"
      "actuation: {inputs: [u1, u2, u3], tau: {x: cos(theta)*u1, y: sin(theta)*u1, theta: u2, rho: u3}}\n";
  return pcdgen::build_model(pcdgen::read_spec_text(text, "knife_rotor.yaml")).r_is_angle;
}

TEST(angles_model, InferredFromPeriodicDynamicsAndARotorThatAppearsNowhereIsALength) {
  // theta enters As and τ only through sin, cos: an angle. rho appears nowhere: not inferred.
  EXPECT_EQ(angles_of(""), (std::vector<bool>{true, false}));
}

TEST(angles_model, TheDeclarationIsTheFullList) {
  EXPECT_EQ(angles_of(", angles: [rho]"), (std::vector<bool>{false, true}));  // theta then a length
  EXPECT_EQ(angles_of(", angles: [theta, rho]"), (std::vector<bool>{true, true}));
  EXPECT_EQ(angles_of(", angles: []"), (std::vector<bool>{false, false}));
}

TEST(angles_model, APotentialThatIsNotPeriodicMakesTheCoordinateALength) {
  // V = k(1 − cos θ) is 2π-periodic; V = k θ²/2 (a torsion spring) is not.
  EXPECT_EQ(angles_of("", "k*(1 - cos(theta))"), (std::vector<bool>{true, false}));
  EXPECT_EQ(angles_of("", "k/2*theta^2"), (std::vector<bool>{false, false}));
  // Declared, the spring on rho is refused (the bad-input corpus checks the message and place).
  EXPECT_THROW(angles_of(", angles: [rho]", "k/2*rho^2"), std::exception);
  EXPECT_EQ(angles_of(", angles: [rho]", "k*(1 - cos(2*rho))"), (std::vector<bool>{false, true}));
}

TEST(angles_model, EveryAgentGetsTheTemplatesAngles) {
  const std::string text =
      "system: pair\nparameters: {m: 1.0, Ih: 0.1}\ncoordinates: {s: [x, y], r: [theta, l], angles: [theta]}\n"
      "kinetic_energy: m/2*(dx^2 + dy^2) + Ih/2*dtheta^2 + m/2*dl^2\n"
      "constraints: [sin(theta)*dx - cos(theta)*dy]\n"
      "actuation: {inputs: [u1, u2, u3], tau: {x: cos(theta)*u1, y: sin(theta)*u1, theta: u2, l: u3}}\n"
      "agents: {count: 3}\n";
  const pcdgen::Model model = pcdgen::build_model(pcdgen::read_spec_text(text, "pair.yaml"));
  ASSERT_EQ(model.r.size(), 6u);
  for (unsigned i = 0; i < 6; ++i) EXPECT_EQ(model.r_is_angle[i], model.r[i].name.rfind("theta", 0) == 0) << i;
}

}  // namespace
