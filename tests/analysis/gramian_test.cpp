// exam_: the excitation Gramian of Theorem 4 (analysis/gramian.hpp) against its definition,
// G = Σₖ K Ds(rₖ) Ds(rₖ)ᵀ K, summed densely here point by point; and ∂Ds/∂rⱼ against central
// differences of Ds. The library computes G as K (Σₖ Ds Dsᵀ) K with sparse Ds and keeps only
// the nonzeros of Ds and of each derivative, so the two must agree to rounding.
#include <gtest/gtest.h>

#include <random>

#include "analysis/front_half.hpp"
#include "analysis/gramian.hpp"

namespace pcdgen {
namespace {

FrontHalf formation() {
  return front_half(std::string(PCDGEN_SOURCE_DIR) + "/systems/wmr_formation4.yaml", FrontHalfOptions::analysis());
}

std::vector<Eigen::VectorXd> random_shapes(unsigned nr, int count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd r(nr);
    for (unsigned i = 0; i < nr; ++i) r(i) = u(rng);
    out.push_back(r);
  }
  return out;
}

TEST(ExcitationGramian, EqualsTheDenseSumOfItsDefinition) {
  const FrontHalf f = formation();
  const DsField Ds(f.model, f.decomposition);
  const ExcitationWeight weight = excitation_weight(f.model, pbsc_values(f.model));
  ASSERT_TRUE(weight.quadratic);
  const auto points = random_shapes(Ds.nr(), 5);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(weight.K.rows(), weight.K.cols());
  for (const auto& r : points) {
    const Eigen::MatrixXd KD = weight.K * Ds.value(r);
    dense += KD * KD.transpose();
    EXPECT_LE((Eigen::MatrixXd(Ds.sparse_value(r)) - Ds.value(r)).cwiseAbs().maxCoeff(), 0.0);
  }
  const Eigen::MatrixXd G = excitation_gramian(weight, Ds, points);
  EXPECT_GT(dense.norm(), 1.0);
  EXPECT_LE((G - dense).cwiseAbs().maxCoeff(), 1e-12 * dense.cwiseAbs().maxCoeff());
}

TEST(DsField, DerivativesMatchCentralDifferences) {
  const FrontHalf f = formation();
  const DsField Ds(f.model, f.decomposition);
  const double h = 1e-6;
  for (const auto& r : random_shapes(Ds.nr(), 3))
    for (unsigned j = 0; j < Ds.nr(); ++j) {
      Eigen::VectorXd up = r, down = r;
      up(j) += h;
      down(j) -= h;
      const Eigen::MatrixXd fd = (Ds.value(up) - Ds.value(down)) / (2 * h);
      EXPECT_LE((Ds.derivative(r, j) - fd).cwiseAbs().maxCoeff(), 1e-7) << "r" << j;
    }
}

}  // namespace
}  // namespace pcdgen
