#include "spec/diagnostic.hpp"

#include "spec/spec.hpp"

namespace pcdgen {

std::string SourceLocation::str() const {
  std::string out = file.empty() ? std::string("<spec>") : file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  return out;
}

SourceLocation SourceLocation::shifted(int columns) const {
  SourceLocation moved = *this;
  if (moved.column > 0) moved.column += columns;
  return moved;
}

SpecError::SpecError(SourceLocation where, const std::string& message)
    : std::runtime_error(where.str() + ": error: " + message), where_(std::move(where)), message_(message) {}

SourceLocation location_of(const ExprText& text, std::size_t offset) {
  if (offset < text.positions.size() && text.positions[offset].first > 0)
    return {text.where.file, text.positions[offset].first, text.positions[offset].second};
  if (!text.positions.empty() && text.positions.back().first > 0 && offset >= text.positions.size()) {
    const auto [line, column] = text.positions.back();
    return {text.where.file, line, column + static_cast<int>(offset - text.positions.size()) + 1};
  }
  return text.where.shifted(static_cast<int>(offset));
}

}  // namespace pcdgen
