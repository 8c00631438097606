#pragma once
// Disjoint sets over 0 … n−1, each named by its smallest member: the independent blocks of M
// (analysis/blocks.cpp) and the coupled rows of As Asᵀ (emit/traction_terms.cpp).
#include <algorithm>
#include <numeric>
#include <vector>

namespace pcdgen {

struct UnionFind {
  std::vector<unsigned> parent;
  explicit UnionFind(unsigned n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  unsigned find(unsigned i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(unsigned a, unsigned b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace pcdgen
