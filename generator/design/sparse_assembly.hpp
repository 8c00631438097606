#pragma once
// A sparse Jacobian or Hessian for Ipopt, assembled from a fixed sequence of contributions
// add(row, col, value). The first pass records the sequence and from it the structure (each
// (row, col) once, in the order first met); every later pass must make the same calls in the
// same order and only adds values into the recorded slots. The callers loop over symbolic
// nonzeros (CompiledMatrix::structure) and never skip an entry because of its value, so the
// structure Ipopt is given is the real one at every point, not the nonzeros at one point.
#include <map>
#include <utility>
#include <vector>

#include "design/nlp.hpp"

namespace pcdgen {

class SparseAssembly {
 public:
  // Starts a pass that writes the values, in slot order, to `values` (pattern().size() of them);
  // the first pass may give nullptr: it only records.
  void begin(double* values);
  void add(int row, int col, double value);
  // Ends a pass; throws std::logic_error if it made other calls than the recorded pass.
  void end();
  const SparsePattern& pattern() const { return pattern_; }

 private:
  bool recorded_ = false;
  SparsePattern pattern_;
  std::map<std::pair<int, int>, int> slot_of_;    // while recording
  std::vector<int> sequence_;                     // the slot of each call, in order
  std::vector<std::pair<int, int>> sequence_at_;  // and its (row, col), to check later passes
  double* values_ = nullptr;
  std::size_t next_ = 0;
};

}  // namespace pcdgen
