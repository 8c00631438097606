#pragma once
// The D-optimal criterion shared by the switching-set and profile designs: f = −log det A with
// A = Uᵀ G U, and its exact derivative df = −tr(A⁻¹ dA).
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "design/design.hpp"
#include "design/nlp.hpp"

namespace pcdgen {

struct LogDet {
  bool defined = false;  // A positive definite
  double value = 0;      // log det A
  Eigen::MatrixXd A_inverse;
};

LogDet log_det(const Eigen::MatrixXd& A);

// tr(M B) for a sparse B: Σ M(b, a) B(a, b) over B's nonzeros (a, b). With M = Wᵀ A⁻¹ UK, formed
// once per shape, and B = ∂Ds/∂rⱼ, this is the log-det derivative tr(Wᵀ A⁻¹ UK ∂Ds/∂rⱼ) at the
// cost of ∂Ds/∂rⱼ's few nonzeros (one robot's, in a formation), not of a dense UK ∂Ds/∂rⱼ.
double trace_of_product(const Eigen::MatrixXd& M, const Eigen::SparseMatrix<double>& B);

// Deterministic starting points inside a box: the given ones first (clamped), then uniform
// draws from a fixed seed, `count` in all.
std::vector<std::vector<double>> starting_points(const std::vector<double>& lower, const std::vector<double>& upper,
                                                 const std::vector<std::vector<double>>& given, int count);

// Ipopt from every start where the objective is defined; the best converged point (empty if
// none), with the runs summarised. Without general constraints, variables Ipopt left a hair
// inside an active bound are put on it when that is no worse, so a design at a vertex is
// reported exactly there. `optima`, if given, receives every converged point with its objective,
// in the order of the starts.
std::vector<double> best_local_optimum(const NonlinearProgram& program, const std::vector<std::vector<double>>& starts,
                                       const NlpOptions& options, SolverSummary& summary,
                                       std::vector<std::pair<std::vector<double>, double>>* optima = nullptr);

// Why best_local_optimum found nothing, in words.
std::string no_optimum_reason(const SolverSummary& summary, const std::string& undefined_at_every_start);

}  // namespace pcdgen
