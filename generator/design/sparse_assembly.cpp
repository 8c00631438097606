#include "design/sparse_assembly.hpp"

#include <algorithm>
#include <stdexcept>

namespace pcdgen {

void SparseAssembly::begin(double* values) {
  values_ = values;
  next_ = 0;
  if (recorded_ && values_ != nullptr) std::fill(values_, values_ + pattern_.rows.size(), 0.0);
}

void SparseAssembly::add(int row, int col, double value) {
  if (!recorded_) {
    const auto [it, added] = slot_of_.try_emplace({row, col}, static_cast<int>(pattern_.rows.size()));
    if (added) pattern_.rows.push_back(row), pattern_.cols.push_back(col);
    sequence_.push_back(it->second);
    sequence_at_.emplace_back(row, col);
    return;
  }
  if (next_ >= sequence_.size() || sequence_at_[next_] != std::pair{row, col})
    throw std::logic_error("sparse assembly: the entries differ from the recorded pass");
  if (values_ != nullptr) values_[sequence_[next_]] += value;
  ++next_;
}

void SparseAssembly::end() {
  if (recorded_ && next_ != sequence_.size())
    throw std::logic_error("sparse assembly: fewer entries than the recorded pass");
  recorded_ = true;
  slot_of_.clear();
  values_ = nullptr;
}

}  // namespace pcdgen
