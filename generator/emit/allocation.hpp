#pragma once
// The actuator allocation of eq. (12), Sᵀ(q) B(q) u = rhs, solved at generation where it can be.
// SᵀB splits into independent blocks along its sparsity (one per robot of a formation); when
// every block is square and at most 3×3, each is inverted symbolically (adjugate over
// determinant) and the run time needs no factorisation. Each block's determinant and its
// Hadamard bound Π‖rowᵢ‖ are emitted too, for the singularity test |det| > 1e-12 · bound.
#include <ginac/ginac.h>

#include <vector>

#include "emit/function_body.hpp"

namespace pcdgen {

struct AllocationBlocks {
  bool solvable = false;  // every block square and small enough
  std::vector<std::vector<unsigned>> rows, cols;
};

AllocationBlocks allocation_blocks(const GiNaC::matrix& StB, unsigned max_size = 3);

// Adds the outputs u(j), det(k), bound(k) to `body`, reading the right-hand side from `rhs(i)`.
void add_allocation_outputs(FunctionBody& body, const GiNaC::matrix& StB, const AllocationBlocks& blocks);

}  // namespace pcdgen
