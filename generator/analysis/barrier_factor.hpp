#pragma once
// ∇ϕs and ∇²ϕs of a barrier-augmented potential (docs/obstacles.md) as the product it is:
//     ϕs = ϕ₀ F,  F = 1 + k_o Σ_b 1/β_b,
//     ∇ϕs  = F ∇ϕ₀ + ϕ₀ ∇F,                         ∇F  = −k_o Σ_b ∇β_b / β_b²,
//     ∇²ϕs = F ∇²ϕ₀ + ∇ϕ₀ ∇Fᵀ + ∇F ∇ϕ₀ᵀ + ϕ₀ ∇²F,   ∇²F = −k_o Σ_b (∇²β_b / β_b² − 2 ∇β_b ∇β_bᵀ / β_b³).
// Only ϕ₀'s and each β_b's derivatives are simplified (each is small: a formation's quadratic,
// one robot's or one pair's barrier); the product is left unexpanded, so ϕ₀, F and every β_b
// stay whole subexpressions that the emitter's common-subexpression pass computes once per call
// (emit/cse.hpp). Simplifying the product instead brings every entry over the common denominator
// Π β_b³, whose expanded numerator grows with the number of barriers and coordinates.
#include <ginac/ginac.h>

#include <optional>
#include <utility>
#include <vector>

#include "model/model.hpp"

namespace pcdgen {

struct PotentialDerivatives {
  GiNaC::matrix gradient, hessian;                             // ns × 1, ns × ns
  std::vector<std::pair<unsigned, unsigned>> hessian_pattern;  // row-major; every other entry is 0
};

// Nothing when the model has no barrier factor, or when its ϕs is not literally ϕ₀ · F with the
// model's ϕ₀, k_o and barriers (then the caller differentiates ϕs entry by entry).
std::optional<PotentialDerivatives> barrier_factor_derivatives(const Model& model);

}  // namespace pcdgen
