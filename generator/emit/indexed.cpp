#include "emit/indexed.hpp"

#include <fmt/format.h>

#include <regex>

namespace pcdgen {

std::optional<Indexed> parse_indexed(const std::string& text) {
  static const std::regex form(R"(^([A-Za-z_][A-Za-z0-9_.]*)(\(([0-9]+)(, ([0-9]+))?\)|\[([0-9]+)\])$)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) return std::nullopt;
  if (m[6].matched) return Indexed{m[1], '[', {std::stol(m[6])}};
  Index index{std::stol(m[3])};
  if (m[5].matched) index.push_back(std::stol(m[5]));
  return Indexed{m[1], '(', index};
}

std::string at_variable(const std::string& base, char open, const Index& first, const Index& stride,
                        const std::string& variable) {
  std::vector<std::string> parts;
  for (std::size_t c = 0; c < first.size(); ++c) {
    const std::string term = stride[c] == 0   ? ""
                             : stride[c] == 1 ? variable
                                              : fmt::format("{} * {}", stride[c], variable);
    parts.push_back(term.empty()    ? std::to_string(first[c])
                    : first[c] == 0 ? term
                                    : fmt::format("{} + {}", term, first[c]));
  }
  return fmt::format("{}{}{}{}", base, open, fmt::join(parts, ", "), open == '(' ? ')' : ']');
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
