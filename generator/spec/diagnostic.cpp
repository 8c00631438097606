#include "spec/diagnostic.hpp"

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
    : std::runtime_error(where.str() + ": error: " + message),
      where_(std::move(where)),
      message_(message) {}

}  // namespace pcdgen
