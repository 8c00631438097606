#include "spec/diagnostic.hpp"

#include <cstdio>

#include "spec/spec.hpp"

namespace pcdgen {
namespace {

bool continuation_byte(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

// Every quoted run ('...') longer than the limit is elided in its middle; then the whole message
// is bounded as well, for texts that are not quoted.
std::string shorten(const std::string& message) {
  std::string out;
  std::size_t i = 0;
  while (i < message.size()) {
    const std::size_t open = message.find('\'', i);
    const std::size_t close = open == std::string::npos ? std::string::npos : message.find('\'', open + 1);
    if (close == std::string::npos) {
      out += message.substr(i);
      break;
    }
    out += message.substr(i, open + 1 - i);
    out += elide_middle(message.substr(open + 1, close - open - 1));
    out += '\'';
    i = close + 1;
  }
  return elide_middle(out, 1000);
}

std::string join_messages(const std::vector<SpecError>& errors) {
  std::string out;
  for (const auto& e : errors) out += (out.empty() ? "" : "\n") + std::string(e.what());
  return out;
}

}  // namespace

std::string escape_control(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (b >= 0x20 && b != 0x7F) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", b);
      out += hex;
    }
  }
  return out;
}

std::string elide_middle(const std::string& text, std::size_t limit) {
  if (text.size() <= limit) return text;
  std::size_t head = limit / 2, tail = text.size() - (limit - limit / 2);
  while (head > 0 && continuation_byte(text[head])) --head;
  while (tail < text.size() && continuation_byte(text[tail])) ++tail;
  return text.substr(0, head) + "…" + text.substr(tail);
}

std::string SourceLocation::str() const {
  std::string out = file.empty() ? std::string("<spec>") : escape_control(file);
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
    : std::runtime_error(where.str() + ": error: " + shorten(escape_control(message))),
      where_(std::move(where)),
      message_(shorten(escape_control(message))) {}

SpecErrors::SpecErrors(std::vector<SpecError> errors)
    : std::runtime_error(join_messages(errors)), errors_(std::move(errors)) {}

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
