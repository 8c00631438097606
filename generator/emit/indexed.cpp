#include "emit/indexed.hpp"

#include <fmt/format.h>

namespace pcdgen {

std::optional<Index> Indexed::constant() const {
  Index out;
  for (const IndexTerm& t : index) {
    if (!t.variable.empty()) return std::nullopt;
    out.push_back(t.first);
  }
  return out;
}

namespace {

std::string index_text(const IndexTerm& t) {
  if (t.variable.empty()) return std::to_string(t.first);
  if (!t.table.empty()) return fmt::format("{}[{}][{}]", t.table, t.variable, t.column);
  const std::string term = t.stride == 0   ? ""
                           : t.stride == 1 ? t.variable
                                           : fmt::format("{} * {}", t.stride, t.variable);
  if (term.empty()) return std::to_string(t.first);
  return t.first == 0 ? term : fmt::format("{} + {}", term, t.first);
}

}  // namespace

std::string Indexed::text() const {
  std::string out = base;
  if (element) out += fmt::format("[{}]", *element);
  if (index.empty()) return out;
  std::vector<std::string> parts;
  for (const IndexTerm& t : index) parts.push_back(index_text(t));
  return fmt::format("{}{}{}{}", out, open, fmt::join(parts, ", "), open == '(' ? ')' : ']');
}

Indexed entry(std::string base, const Index& index, char open) {
  Indexed out{std::move(base), std::nullopt, open, {}};
  for (const long i : index) out.index.push_back({i, 0, "", "", 0});
  return out;
}

Indexed whole(std::string base) { return Indexed{std::move(base), std::nullopt, '(', {}}; }

Indexed at_variable(std::string base, char open, const Index& first, const Index& stride, const std::string& variable) {
  Indexed out{std::move(base), std::nullopt, open, {}};
  for (std::size_t c = 0; c < first.size(); ++c)
    out.index.push_back({first[c], stride[c], stride[c] == 0 ? "" : variable, "", 0});
  return out;
}

std::optional<Index> affine_stride(const std::vector<Index>& at) {
  if (at.size() < 2) return std::nullopt;
  Index stride(at[0].size());
  bool moves = false;
  for (std::size_t c = 0; c < stride.size(); ++c) {
    stride[c] = at[1][c] - at[0][c];
    if (stride[c] < 0) return std::nullopt;
    moves = moves || stride[c] > 0;
  }
  if (!moves) return std::nullopt;
  for (std::size_t k = 2; k < at.size(); ++k)
    for (std::size_t c = 0; c < stride.size(); ++c)
      if (at[k][c] != at[0][c] + stride[c] * static_cast<long>(k)) return std::nullopt;
  return stride;
}

}  // namespace pcdgen
