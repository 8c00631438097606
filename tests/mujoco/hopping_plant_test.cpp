// The hopping robot's MJCF (systems/mjcf/hopping_robot.xml): in zero gravity its nonholonomic
// constraint Ib θ̇b + ml l² θ̇l = 0 is nothing but MuJoCo's conservation of angular momentum.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hopping_robot/hopping_robot.hpp"
#include "pcdgen/mujoco_simulation.hpp"
#include "pcdgen/simulator_options.hpp"

namespace {
using Model = pcdgen_sys_hopping_robot::Model;
using pcdgen::Vec;

pcdgen::MujocoPlantSpec hopping_plant() {
  pcdgen::MujocoPlantSpec s;
  s.mjcf = PCDGEN_SOURCE_DIR "/systems/mjcf/hopping_robot.xml";
  s.joints = {{"theta_b", "body_angle"}, {"theta_l", "leg_angle"}, {"l", "leg_length"}};
  s.actuators = {{"tau_w", "hip_motor"}, {"f_l", "leg_motor"}};
  return s;
}

// The leg's point mass has the inertia 1e-9 kg m² about its own centre (MuJoCo's minimum is
// positive), read from the MJCF: the one term T lacks.
double leg_point_inertia(const pcdgen::MujocoPlant<Model>& plant) {
  const mjModel* m = plant.model();
  return m->body_inertia[3 * mj_name2id(m, mjOBJ_BODY, "leg") + 2];
}

// T = Ib/2 θ̇b² + ml l²/2 θ̇l² + ml/2 l̇², on states with Ib θ̇b + ml l² θ̇l = 0.
TEST(MujocoHopping, KineticEnergyEqualsTheSpecsOnTheConstraint) {
  pcdgen::MujocoPlant<Model> plant;
  ASSERT_EQ(plant.load(hopping_plant()), "");
  const Model::Params P;
  const double Ip = leg_point_inertia(plant);
  EXPECT_LT(Ip, 1e-8);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-3, 3), length(0.5, 1.5);
  for (int k = 0; k < 50; ++k) {
    Vec<3> q, dq;
    q << angle(rng), angle(rng), length(rng);
    dq(1) = rate(rng);
    dq(0) = -P.p_ml * q(2) * q(2) * dq(1) / P.p_Ib;
    dq(2) = rate(rng);
    plant.set_state(q, dq);
    const double spec =
        P.p_Ib / 2 * dq(0) * dq(0) + P.p_ml * q(2) * q(2) / 2 * dq(1) * dq(1) + P.p_ml / 2 * dq(2) * dq(2);
    EXPECT_NEAR(plant.kinetic_energy(), spec + Ip / 2 * dq(1) * dq(1), 1e-10 * (1 + spec)) << "sample " << k;
  }
}

// Free flight with the leg swinging out: the angular momentum about the hip, Ib θ̇b + (ml l² + Ip) θ̇l
// with the leg's point inertia Ip, stays zero to round-off; the spec's As ṡ differs from it by Ip θ̇l.
TEST(MujocoHopping, FreeFlightKeepsZeroAngularMomentum) {
  pcdgen::MujocoPlant<Model> plant;
  ASSERT_EQ(plant.load(hopping_plant()), "");
  const Model::Params P;
  Vec<3> q, dq;
  q << 0, 0, 0.6;
  dq << 0, 1.0, 0.2;
  const double Ip = leg_point_inertia(plant);
  dq(0) = -(P.p_ml * q(2) * q(2) + Ip) * dq(1) / P.p_Ib;
  plant.set_state(q, dq);
  double worst = 0, worst_spec = 0;
  for (int k = 0; k < 1000; ++k) {
    plant.step();
    plant.read(q, dq);
    worst = std::max(worst, std::abs(P.p_Ib * dq(0) + (P.p_ml * q(2) * q(2) + Ip) * dq(1)));
    worst_spec = std::max(worst_spec, std::abs(P.p_Ib * dq(0) + P.p_ml * q(2) * q(2) * dq(1)));
  }
  EXPECT_GT(q(2), 0.8);  // the leg did swing out: l grew
  std::printf("worst angular momentum %.3g, spec residual %.3g, l %.4g\n", worst, worst_spec, q(2));
  EXPECT_LT(worst, 1e-13);  // round-off over 1000 steps of terms of order 1
  EXPECT_LT(worst_spec, 2 * Ip * 1.0);
}

struct NullLog {
  void header() const {}
  template <class Row>
  void row(const Row&) const {}
};

// Both controllers stop on MuJoCo as on the ideal plant: within the certified level set, the leg
// at its target length.
TEST(MujocoHopping, PbvcAndPbscConverge) {
  for (const auto controller : {pcdgen::Controller::pbvc, pcdgen::Controller::pbsc}) {
    auto plant = std::make_unique<pcdgen::MujocoPlant<Model>>();
    ASSERT_EQ(plant->load(hopping_plant()), "");
    pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Model>();
    c.settings.controller = controller;
    const Model::Params P;
    Model::Gains G;
    Model::controller_gains(G, pcdgen::gain_set(controller));
    Vec<3> q0, dq0;
    Model::initial_state(P, G, q0, dq0);
    const pcdgen::MujocoSummary r = pcdgen::mujoco_simulate<Model>(P, G, q0, dq0, c.settings, *plant, NullLog{});
    ASSERT_EQ(r.error, "");
    const char* name = controller == pcdgen::Controller::pbvc ? "pbvc" : "pbsc";
    std::printf("%s: t_stop %.3f phi %.4g (stop %.3g) err %.4g e_r %.4g resid %.3g u %.4g %.4g lim %.3g %.3g\n", name,
                r.run.t_stop, r.run.phi_s_final, r.run.stop_phi, r.run.error_final, r.run.error_r_max,
                r.run.max_constraint_residual, r.run.inputs[0].peak_u, r.run.inputs[1].peak_u,
                r.run.inputs[0].limited_fraction, r.run.inputs[1].limited_fraction);
    EXPECT_TRUE(r.run.converged) << name;
    EXPECT_LE(r.run.phi_s_final, r.run.stop_phi) << name;
    EXPECT_LT(r.run.error_r_max, 1e-2) << name;
    EXPECT_LT(r.run.max_constraint_residual, 1e-8) << name;  // the leg's 1e-9 kg m² times its rate
  }
}
}  // namespace
