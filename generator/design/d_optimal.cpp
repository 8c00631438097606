#include "design/d_optimal.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>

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

double trace_of_product(const Eigen::MatrixXd& M, const Eigen::SparseMatrix<double>& B) {
  if (M.rows() != B.cols() || M.cols() != B.rows()) throw std::logic_error("trace_of_product: shapes do not match");
  double t = 0;
  for (int b = 0; b < B.outerSize(); ++b)
    for (Eigen::SparseMatrix<double>::InnerIterator it(B, b); it; ++it) t += M(b, it.row()) * it.value();
  return t;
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

namespace {
void snap_to_bounds(std::vector<double>& x, const std::vector<double>& lower, const std::vector<double>& upper) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double tol = 1e-6 * std::max(1.0, upper[i] - lower[i]);
    if (std::abs(x[i] - lower[i]) < tol) x[i] = lower[i];
    if (std::abs(x[i] - upper[i]) < tol) x[i] = upper[i];
  }
}
}  // namespace

std::vector<double> best_local_optimum(const NonlinearProgram& program, const std::vector<std::vector<double>>& starts,
                                       const NlpOptions& options, SolverSummary& summary,
                                       std::vector<std::pair<std::vector<double>, double>>* optima) {
  std::vector<double> best;
  double best_f = 0;
  for (const auto& start : starts) {
    double f = 0;
    if (!program.objective(start.data(), f)) continue;  // e.g. a singular Gramian: no direction to follow
    ++summary.starts;
    NlpResult r = solve_nlp(program, start, options);
    summary.iterations += r.iterations;
    if (!r.converged) {
      if (summary.status.empty()) summary.status = r.status;
      continue;
    }
    ++summary.converged;
    if (program.g_lower.empty()) {
      std::vector<double> snapped = r.x;
      snap_to_bounds(snapped, program.x_lower, program.x_upper);
      double fs = 0, fx = 0;
      if (program.objective(snapped.data(), fs) && program.objective(r.x.data(), fx) && fs <= fx + 1e-12 * std::abs(fx))
        r.x = snapped;
    }
    if (!program.objective(r.x.data(), f)) continue;
    if (optima) optima->emplace_back(r.x, f);
    if (best.empty() || f < best_f) best = r.x, best_f = f;
  }
  if (!best.empty()) summary.status = "converged";
  return best;
}

std::string no_optimum_reason(const SolverSummary& summary, const std::string& undefined_at_every_start) {
  if (summary.starts == 0) return undefined_at_every_start;
  return fmt::format("Ipopt did not converge from any of {} starts ({})", summary.starts, summary.status);
}

}  // namespace pcdgen
