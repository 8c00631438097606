#include "emit/allocation.hpp"

#include <fmt/format.h>

#include <map>
#include <numeric>

#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

unsigned find(std::vector<unsigned>& parent, unsigned i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

GiNaC::matrix minor_matrix(const GiNaC::matrix& m, unsigned skip_row, unsigned skip_col) {
  GiNaC::matrix out(m.rows() - 1, m.cols() - 1);
  for (unsigned i = 0, a = 0; i < m.rows(); ++i) {
    if (i == skip_row) continue;
    for (unsigned j = 0, b = 0; j < m.cols(); ++j) {
      if (j == skip_col) continue;
      out(a, b++) = m(i, j);
    }
    ++a;
  }
  return out;
}

}  // namespace

AllocationBlocks allocation_blocks(const GiNaC::matrix& StB, unsigned max_size) {
  const unsigned rows = StB.rows(), cols = StB.cols();
  // Union-find over rows (0 … rows-1) and columns (rows … rows+cols-1) joined by nonzero entries.
  std::vector<unsigned> parent(rows + cols);
  std::iota(parent.begin(), parent.end(), 0u);
  for (unsigned i = 0; i < rows; ++i)
    for (unsigned j = 0; j < cols; ++j)
      if (!is_zero_exactly(StB(i, j))) parent[find(parent, i)] = find(parent, rows + j);
  std::map<unsigned, unsigned> block_of;  // root -> block index, in order of first appearance
  AllocationBlocks out;
  auto block = [&](unsigned node) {
    const unsigned root = find(parent, node);
    auto [it, fresh] = block_of.emplace(root, static_cast<unsigned>(out.rows.size()));
    if (fresh) out.rows.emplace_back(), out.cols.emplace_back();
    return it->second;
  };
  for (unsigned i = 0; i < rows; ++i) out.rows[block(i)].push_back(i);
  for (unsigned j = 0; j < cols; ++j) out.cols[block(rows + j)].push_back(j);
  out.solvable = rows == cols && rows > 0;
  for (std::size_t k = 0; k < out.rows.size() && out.solvable; ++k)
    out.solvable = out.rows[k].size() == out.cols[k].size() && out.rows[k].size() <= max_size;
  return out;
}

void add_allocation_outputs(FunctionBody& body, const GiNaC::matrix& StB, const AllocationBlocks& blocks) {
  std::vector<GiNaC::symbol> rhs;
  for (unsigned i = 0; i < StB.rows(); ++i) {
    rhs.emplace_back(fmt::format("rhs{}", i));  // a generated local: no spec name lacks a prefix
    body.inputs.push_back({rhs.back(), fmt::format("rhs{}", i), entry("rhs", {i})});
  }
  for (std::size_t k = 0; k < blocks.rows.size(); ++k) {
    const auto& R = blocks.rows[k];
    const auto& C = blocks.cols[k];
    const unsigned size = static_cast<unsigned>(R.size());
    GiNaC::matrix m(size, size);
    for (unsigned a = 0; a < size; ++a)
      for (unsigned b = 0; b < size; ++b) m(a, b) = StB(R[a], C[b]);
    const ex det = simplify(m.determinant());
    ex bound = 1;
    for (unsigned a = 0; a < size; ++a) {
      ex norm2 = 0;
      for (unsigned b = 0; b < size; ++b) norm2 += GiNaC::pow(m(a, b), 2);
      bound *= GiNaC::sqrt(simplify(norm2));
    }
    body.outputs.push_back({entry("det", {static_cast<long>(k)}), det});
    body.outputs.push_back({entry("bound", {static_cast<long>(k)}), bound});
    // u_C = adj(m) rhs_R / det, adj(m)(b, a) = (−1)^{a+b} det(minor(a, b)).
    for (unsigned b = 0; b < size; ++b) {
      ex sum = 0;
      for (unsigned a = 0; a < size; ++a) {
        const ex cofactor = size == 1 ? ex(1) : ((a + b) % 2 ? -1 : 1) * minor_matrix(m, a, b).determinant();
        sum += cofactor * rhs[R[a]];
      }
      body.outputs.push_back({entry("u", {static_cast<long>(C[b])}), simplify(sum) / det});
    }
  }
}

}  // namespace pcdgen
