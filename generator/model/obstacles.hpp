#pragma once
// Obstacles and robot-robot separation in the model (docs/obstacles.md): where each robot's
// position is among s, the obstacles inflated by the robot's radius, and the barrier functions
// β_o(s) > 0 of the free space that multiply the spec's potential,
//     ϕs = ϕ₀ · (1 + k_o Σ_o 1/β_o),
// so ϕs ≥ 0 has the zeros of ϕ₀ in the free space and no others, ∇ϕs = 0 wherever ϕ₀ = ∇ϕ₀ = 0,
// and ϕs → ∞ at every obstacle's boundary where ϕ₀ > 0. Numeric clearances (Euclidean, exact)
// are here too, for the analysis, the spec checks and the simulator's clearance columns.
#include <ginac/ginac.h>

#include <array>
#include <string>
#include <vector>

#include "pcdgen/clearance.hpp"
#include "spec/obstacles_block.hpp"

namespace pcdgen {

struct ObstacleBarrier {
  std::string name;  // disc1, polygon2, robots1-2
  GiNaC::ex beta;    // > 0 exactly in the free space, ≈ the distance [m] near its boundary
};

struct ObstacleSetup {
  ObstaclesSpec spec;                             // discs, polygons, radius, separation, workspace
  std::vector<std::array<unsigned, 2>> position;  // per robot: the indices of (x, y) among s
  double separation = 0;                          // least centre distance of two robots (0: none)
  GiNaC::ex phi0 = 0;                             // the potential before the barrier factor
  GiNaC::ex gain = 0;                             // k_o [m], exact
  std::vector<ObstacleBarrier> barriers;
};

// The names of the clearance columns: disc1 …, polygon1 …, then robots when there are two or more.
std::vector<std::string> clearance_names(const ObstacleSetup& o);
// The obstacles as the runtime's clearance tables (runtime/pcdgen/clearance.hpp), so the analysis,
// the CSV's columns and the simulator's Monte Carlo measure with one function. It owns the tables
// its geometry() points into: not copyable.
class ClearanceTables {
 public:
  explicit ClearanceTables(const ObstacleSetup& o);
  ClearanceTables(const ClearanceTables&) = delete;
  ClearanceTables& operator=(const ClearanceTables&) = delete;
  const ClearanceGeometry& geometry() const { return geometry_; }

 private:
  std::vector<std::array<int, 2>> position_;
  std::vector<ClearanceDisc> discs_;
  std::vector<ClearancePolygon> polygons_;
  ClearanceGeometry geometry_;
};

// The least clearance [m] of every robot to each obstacle (distance of its centre minus its
// radius; negative inside) and, last, the least centre distance minus the separation over pairs.
std::vector<double> clearances(const ObstacleSetup& o, const double* s);
// The exact rational of a decimal the spec wrote (0.3 → 3/10), so ϕs stays rational like the
// rest of the model; other doubles (a polygon's unit normals) to 15 decimals.
GiNaC::ex obstacle_rational(double v);  // (analysis/witness.hpp has the general exact_decimal)

}  // namespace pcdgen
