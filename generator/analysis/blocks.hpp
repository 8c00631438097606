#pragma once
// Independent subsystems: coordinates coupled neither through M nor through a constraint row
// (nor through the shape variables their entries depend on) decompose separately, and the
// decomposition of the whole is the block-diagonal assembly of theirs. Stacked agents are the
// typical case; finding blocks from the sparsity pattern keeps analysis linear in N.
#include <vector>

#include "model/model.hpp"

namespace pcdgen {

struct Block {
  std::vector<unsigned> s;     // indices into model.s
  std::vector<unsigned> r;     // indices into model.r
  std::vector<unsigned> rows;  // constraint rows acting on this block
};

std::vector<Block> find_blocks(const Model& model);

}  // namespace pcdgen
