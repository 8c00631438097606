#pragma once
// What the theory needs of a ϕs with obstacle barriers (docs/obstacles.md): ϕs ≥ 0 with its only
// zero at s_d, decided exactly where ϕ₀ is a quadratic form, else "not decided"; and the critical
// points of ϕs in the workspace found by two searches from the same starts, each point with its
// Hessian's index: Newton on ∇ϕs = 0, and a descent on ϕs within the free space polished by
// Newton (Newton's basins can miss a minimum a gradient flow falls into). Saddles are unavoidable
// around obstacles (their stable manifolds have measure zero), so the gradient-like closed loop
// converges from almost every initial state, not from every one.
#include <string>
#include <vector>

#include "model/model.hpp"

namespace pcdgen {

struct NavigationCriticalPoint {
  std::vector<double> s;
  double phi = 0, gradient_norm = 0;
  std::vector<double> eigenvalues;  // of the Hessian of ϕs, ascending
  int index = 0;                    // negative eigenvalues
  int degenerate = 0;               // eigenvalues within the tolerance of zero
  std::string kind;                 // minimum | saddle | maximum | degenerate
  std::vector<double> clearances;   // as clearance_names (model/obstacles.hpp)
  std::string found_by;             // newton | descent (the first search that reached it)
};

struct NavigationAnalysis {
  bool present = false;
  // ϕs ≥ 0 with its only zero at s_d: proved | not decided (never refuted: we look for no witness).
  std::string nonnegative = "not decided";
  std::string nonnegative_evidence;
  int zero_set_dimension = -1;    // of s_d + null(H) where ϕ₀ is a semidefinite quadratic form
  int starts = 0, converged = 0;  // Newton on ∇ϕs = 0
  int descent_converged = 0;      // descents whose Newton polish reached ∇ϕs = 0
  std::size_t descent_new = 0;    // distinct points the descent found that Newton had not
  bool searched = false;
  std::string not_searched_reason;
  std::vector<NavigationCriticalPoint> points;  // distinct, by ϕs ascending
  std::size_t points_left_out = 0;
  // Among all points found, listed or not: minima with ϕs > 0 (traps), and points of index ≥ 1.
  int spurious_minima = 0, saddles = 0;
  std::vector<double> zero;               // the zero of ϕ₀ the claim is about (s_d, or a formation's s*)
  std::vector<double> clearance_at_goal;  // there
  std::size_t translates = 0;             // degenerate points listed once (a formation's translations)
};

// A minimum with ϕs > 0: the barriers made a trap, and runs that fall into it stop away from the
// goal, on a set of positive measure.
bool is_spurious_minimum(const NavigationCriticalPoint& p);

NavigationAnalysis analyse_navigation(const Model& model);

}  // namespace pcdgen
