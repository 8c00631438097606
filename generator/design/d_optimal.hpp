#pragma once
// The D-optimal criterion shared by the switching-set and profile designs: f = −log det A with
// A = Uᵀ G U, and its exact derivative df = −tr(A⁻¹ dA).
#include <Eigen/Dense>
#include <random>
#include <vector>

namespace pcdgen {

struct LogDet {
  bool defined = false;  // A positive definite
  double value = 0;      // log det A
  Eigen::MatrixXd A_inverse;
};

LogDet log_det(const Eigen::MatrixXd& A);

// Deterministic starting points inside a box: the given ones first (clamped), then uniform
// draws from a fixed seed, `count` in all.
std::vector<std::vector<double>> starting_points(const std::vector<double>& lower, const std::vector<double>& upper,
                                                 const std::vector<std::vector<double>>& given, int count);

// Ipopt stops a hair inside active bounds; put such variables on the bound so a design at a
// vertex is reported exactly there.
void snap_to_bounds(std::vector<double>& x, const std::vector<double>& lower, const std::vector<double>& upper);

}  // namespace pcdgen
