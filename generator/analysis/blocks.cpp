#include "analysis/blocks.hpp"

#include <algorithm>
#include <map>

#include "analysis/union_find.hpp"

namespace pcdgen {

std::vector<Block> find_blocks(const Model& model) {
  const unsigned n = model.n(), ns = model.ns();
  const auto q = model.q();
  UnionFind uf(n);
  // Unites index i with every coordinate that expression e depends on.
  auto depends = [&](unsigned i, const GiNaC::ex& e) {
    for (unsigned k = ns; k < n; ++k)  // entries depend on r only (checked by the model builder)
      if (e.has(q[k])) uf.unite(i, k);
  };
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      const GiNaC::ex& e = model.M(i, j);
      if (e.is_zero()) continue;
      uf.unite(i, j);
      depends(i, e);
    }
  std::vector<int> row_anchor(model.p(), -1);
  for (unsigned row = 0; row < model.p(); ++row)
    for (unsigned j = 0; j < ns; ++j) {
      const GiNaC::ex& e = model.constraint_s(row, j);
      if (e.is_zero()) continue;
      if (row_anchor[row] < 0) row_anchor[row] = static_cast<int>(j);
      uf.unite(static_cast<unsigned>(row_anchor[row]), j);
      depends(j, e);
    }
  std::map<unsigned, Block> by_root;  // ordered by smallest member: blocks in coordinate order
  for (unsigned i = 0; i < n; ++i) {
    Block& b = by_root[uf.find(i)];
    if (i < ns)
      b.s.push_back(i);
    else
      b.r.push_back(i - ns);
  }
  for (unsigned row = 0; row < model.p(); ++row) {
    const unsigned anchor = row_anchor[row] < 0 ? 0 : static_cast<unsigned>(row_anchor[row]);
    by_root[uf.find(anchor)].rows.push_back(row);
  }
  std::vector<Block> out;
  for (auto& [root, b] : by_root) out.push_back(std::move(b));
  return out;
}

}  // namespace pcdgen
