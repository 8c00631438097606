#pragma once
// A nonlinear program and its solution by Ipopt (interior point, exact or limited-memory
// Hessian). Jacobian and Hessian are dense unless the program gives their sparsity: the
// separation problems of a formation have hundreds of variables whose constraints each touch a
// few robots, and a dense structure would make Ipopt factor a dense KKT matrix.
// Ipopt stays silent unless `verbose`; it never reads an ipopt.opt from the working directory,
// so a stray file cannot change a design.
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace pcdgen {

// The (row, col) of every entry that can be nonzero, each once; values are passed in this order.
struct SparsePattern {
  std::vector<int> rows, cols;
  std::size_t size() const { return rows.size(); }
};

struct NonlinearProgram {
  std::vector<double> x_lower, x_upper;  // variable bounds (±inf allowed)
  std::vector<double> g_lower, g_upper;  // constraint bounds, one per constraint
  // Each callback returns false when it cannot evaluate at x (Ipopt then shortens its step).
  std::function<bool(const double* x, double& f)> objective;
  std::function<bool(const double* x, double* grad)> gradient;
  std::function<bool(const double* x, double* g)> constraints;  // may be empty if none
  // Dense row-major m x n, or with jacobian_pattern the values of its entries in that order.
  std::function<bool(const double* x, double* jacobian)> constraint_jacobian;
  // Optional exact Hessian of the Lagrangian σ∇²f + Σ λᵢ∇²gᵢ, dense n x n (column-major, only the
  // lower triangle is read), or with hessian_pattern (lower triangle: row >= col) the values of
  // its entries in that order. Without it Ipopt uses a limited-memory approximation.
  std::function<bool(const double* x, double sigma, const double* lambda, double* hessian)> lagrangian_hessian;
  std::optional<SparsePattern> jacobian_pattern, hessian_pattern;
};

struct NlpOptions {
  bool verbose = false;
  int max_iterations = 500;
  double tolerance = 1e-9;
};

struct NlpResult {
  bool converged = false;  // Ipopt reached its tolerance (or an acceptable level)
  std::string status;      // Ipopt's verdict in words
  std::vector<double> x;
  double objective = 0;
  int iterations = 0;
};

NlpResult solve_nlp(const NonlinearProgram& program, const std::vector<double>& start, const NlpOptions& options = {});

}  // namespace pcdgen
