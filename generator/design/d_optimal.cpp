#include "design/d_optimal.hpp"

#include <algorithm>
#include <cmath>

namespace pcdgen {

LogDet log_det(const Eigen::MatrixXd& A) {
  LogDet out;
  const Eigen::LLT<Eigen::MatrixXd> llt(A);
  if (llt.info() != Eigen::Success) return out;
  const Eigen::VectorXd diag = Eigen::MatrixXd(llt.matrixL()).diagonal();
  if (diag.minCoeff() <= 0 || !std::isfinite(diag.maxCoeff())) return out;
  out.defined = true;
  out.value = 2 * diag.array().log().sum();
  out.A_inverse = llt.solve(Eigen::MatrixXd::Identity(A.rows(), A.cols()));
  return out;
}

std::vector<std::vector<double>> starting_points(const std::vector<double>& lower, const std::vector<double>& upper,
                                                 const std::vector<std::vector<double>>& given, int count) {
  const std::size_t n = lower.size();
  std::vector<std::vector<double>> out;
  for (auto x : given) {
    for (std::size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], lower[i], upper[i]);
    out.push_back(x);
  }
  std::mt19937 rng(20170101u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  while (static_cast<int>(out.size()) < std::max(count, 1)) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = lower[i] + (upper[i] - lower[i]) * unit(rng);
    out.push_back(x);
  }
  return out;
}

void snap_to_bounds(std::vector<double>& x, const std::vector<double>& lower, const std::vector<double>& upper) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double tol = 1e-6 * std::max(1.0, upper[i] - lower[i]);
    if (std::abs(x[i] - lower[i]) < tol) x[i] = lower[i];
    if (std::abs(x[i] - upper[i]) < tol) x[i] = upper[i];
  }
}

}  // namespace pcdgen
