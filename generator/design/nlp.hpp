#pragma once
// A small, dense nonlinear program and its solution by Ipopt (interior point, limited-memory
// Hessian). The design problems of Theorem 4 are a few dozen variables at most, so dense
// Jacobians keep the callers simple. Ipopt stays silent unless `verbose`; it never reads an
// ipopt.opt from the working directory, so a stray file cannot change a design.
#include <functional>
#include <string>
#include <vector>

namespace pcdgen {

struct NonlinearProgram {
  std::vector<double> x_lower, x_upper;  // variable bounds (±inf allowed)
  std::vector<double> g_lower, g_upper;  // constraint bounds, one per constraint
  // Each callback returns false when it cannot evaluate at x (Ipopt then shortens its step).
  std::function<bool(const double* x, double& f)> objective;
  std::function<bool(const double* x, double* grad)> gradient;
  std::function<bool(const double* x, double* g)> constraints;                 // may be empty if none
  std::function<bool(const double* x, double* jacobian)> constraint_jacobian;  // dense, row-major m x n
  // Optional exact Hessian of the Lagrangian σ∇²f + Σ λᵢ∇²gᵢ, dense n x n (column-major, only the
  // lower triangle is read). Without it Ipopt uses a limited-memory approximation.
  std::function<bool(const double* x, double sigma, const double* lambda, double* hessian)> lagrangian_hessian;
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
