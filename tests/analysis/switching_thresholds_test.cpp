// exam_: Theorem 3's thresholds against the closed form of Lemma 2's argument restated for the
// basis: for the vertical coin, Ds = [ρ cos θ; ρ sin θ; 1]: DsᵀDs = ρ² + 1 and Hs = mρ² + J, so
// λ̄ = Hs/(ρ² + 1), c̄ = ρ² + 1 and εv* = 2 σ(bs)(D − 2δm)/(c̄ λ̄) = 2 bs (D − 2δm)/(mρ² + J). For
// the hopping robot, which switches at its bounds l = d and l = (1 + α)d, see below.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "analysis/front_half.hpp"
#include "analysis/numeric.hpp"
#include "analysis/switching_thresholds.hpp"

namespace pcdgen {
namespace {

struct Coin {
  FrontHalf front = front_half(std::string(PCDGEN_SOURCE_DIR) + "/systems/vertical_coin.yaml");
  const Model& model = front.model;
  const Decomposition& d = front.decomposition;
  ControlTerms& terms = front.control;
};

TEST(SwitchingThresholds, CoinMatchesLemmaTwoInClosedForm) {
  Coin c;
  const double D = 0.026968, m = 2.0, J = 1.5, rho = 1.0;  // the spec's values; D chosen
  ASSERT_EQ(c.terms.pbsc_gains.bs.size(), 1u);
  const double bs = c.terms.pbsc_gains.bs[0];  // the PBSC's damping gain (tuned: read, not written here)
  c.terms.pbsc_thresholds.given.clear();
  const ThresholdDerivation t = switching_thresholds(c.model, c.d, c.terms, D, "test");
  ASSERT_TRUE(t.available) << t.reason;
  EXPECT_DOUBLE_EQ(t.value.delta_m, D / 4);
  EXPECT_DOUBLE_EQ(t.value.separation, D / 2);
  // Certified upper bounds: never below the closed form, and (constant matrices) within 1e-9 of it.
  ASSERT_TRUE(t.certified) << t.bound_method;
  EXPECT_GE(t.basis_stretch, rho * rho + 1);
  EXPECT_LE(t.basis_stretch, (rho * rho + 1) * (1 + 1e-9));
  EXPECT_GE(t.hs_gain, (m * rho * rho + J) / (rho * rho + 1));
  EXPECT_LE(t.hs_gain, (m * rho * rho + J) / (rho * rho + 1) * (1 + 1e-9));
  EXPECT_LE(t.value.eps_v_bound, 2 * bs * (D / 2) / (m * rho * rho + J));
  EXPECT_NEAR(t.value.eps_v_bound, 2 * bs * (D / 2) / (m * rho * rho + J), 1e-9);
  EXPECT_DOUBLE_EQ(t.value.eps_v, 0.9 * t.value.eps_v_bound);
  EXPECT_FALSE(t.eps_v_above_bound);
}

TEST(SwitchingThresholds, ASpecEpsVAboveTheBoundIsKeptButFlagged) {
  Coin c;
  c.terms.pbsc_thresholds.value.eps_v = 0.3, c.terms.pbsc_thresholds.given.insert("eps_v");
  const ThresholdDerivation t = switching_thresholds(c.model, c.d, c.terms, 0.026968, "test");
  EXPECT_DOUBLE_EQ(t.value.eps_v, 0.3);
  EXPECT_TRUE(t.eps_v_above_bound);
}

TEST(SwitchingThresholds, ASpecDeltaMTooWideForTheStripsFallsBackToAQuarterOfD) {
  Coin c;
  c.terms.pbsc_thresholds.value.delta_m = 0.5,
  c.terms.pbsc_thresholds.given.insert("delta_m");  // strips 2δm = 1 wide would overlap: D − 2δm < 0
  const ThresholdDerivation t = switching_thresholds(c.model, c.d, c.terms, 0.026968, "test");
  EXPECT_DOUBLE_EQ(t.value.delta_m, 0.026968 / 4);
  EXPECT_NE(t.delta_m_source.find("no gap"), std::string::npos) << t.delta_m_source;
  c.terms.pbsc_thresholds.value.delta_m = 0.005;  // narrow enough: the spec's value stands
  EXPECT_DOUBLE_EQ(switching_thresholds(c.model, c.d, c.terms, 0.026968, "test").value.delta_m, 0.005);
}

// The hopping robot: Ds = [ml l²; −Ib], Hs = Ib ml l²(ml l² + Ib), DsᵀDs = ml² l⁴ + Ib², l ∈ [d,
// (1 + α)d] = [0.5, 1.5], switching at both ends. With y = ml l²/Ib: λ = Hs/DsᵀDs = Ib y(y + 1)/(y² + 1),
// whose maximum is at y = 1 + √2 (inside: y ∈ [0.5, 4.5]), λ̄ = Ib (1 + √2)/2; c̄ = ml² (1.5)⁴ + Ib²
// at the upper bound, where the robot switches, and which sampling 5–95 % of the bounds misses.
TEST(SwitchingThresholds, HoppingRobotIsBoundedOverTheWholeBoundsWhereItSwitches) {
  FrontHalf f = front_half(std::string(PCDGEN_SOURCE_DIR) + "/systems/hopping_robot.yaml");
  const double Ib = 0.5, ml = 1.0, D = 0.5, hi = 1.5;  // the spec's values; D chosen
  ASSERT_EQ(f.control.pbsc_gains.bs.size(), 1u);
  const double bs = f.control.pbsc_gains.bs[0];  // the PBSC's damping gain (tuned: read, not written here)
  f.control.pbsc_thresholds.given.clear();
  const ThresholdDerivation t = switching_thresholds(f.model, f.decomposition, f.control, D, "test");
  ASSERT_TRUE(t.available) << t.reason;
  ASSERT_TRUE(t.certified) << t.bound_method;
  const double c_bar = ml * ml * std::pow(hi, 4) + Ib * Ib, lambda_bar = Ib * (1 + std::sqrt(2.0)) / 2;
  EXPECT_GE(t.basis_stretch, c_bar);
  EXPECT_LE(t.basis_stretch, c_bar * 1.01);
  EXPECT_GE(t.hs_gain, lambda_bar);
  EXPECT_LE(t.hs_gain, lambda_bar * 1.01);
  const double closed_form = 2 * bs * (D / 2) / (c_bar * lambda_bar);
  EXPECT_LE(t.value.eps_v_bound, closed_form);
  EXPECT_GE(t.value.eps_v_bound, closed_form * 0.98);
  // The old derivation: the largest eigenvalues at 64 points of 5–95 % of the bounds.
  Sampler sampler(f.model, 20170316u);
  double old_c = 0, old_lambda = 0;
  for (int k = 0; k < 64; ++k) {
    const SamplePoint at = sampler.next();
    const Eigen::MatrixXd Hs = evaluate(f.decomposition.Hs, at.values), Ds = evaluate(f.decomposition.Ds, at.values);
    const Eigen::MatrixXd G = Ds.transpose() * Ds;
    old_lambda =
        std::max(old_lambda, Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(Hs, G).eigenvalues().maxCoeff());
    old_c = std::max(old_c, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G).eigenvalues().maxCoeff());
  }
  const double old_bound = 2 * bs * (D / 2) / (old_c * old_lambda);
  EXPECT_LT(old_c, c_bar * 0.95);  // the sample missed the switching configuration l = 1.5
  EXPECT_GT(old_bound, closed_form);
  EXPECT_LT(t.value.eps_v_bound, old_bound);
}

TEST(SwitchingThresholds, UnseparatedManifoldsGiveNoThresholds) {
  Coin c;
  EXPECT_FALSE(switching_thresholds(c.model, c.d, c.terms, 0.0, "test").available);
}

}  // namespace
}  // namespace pcdgen
