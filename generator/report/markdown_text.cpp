#include "report/markdown_text.hpp"

#include <algorithm>
#include <cstdint>
#include <string_view>

namespace pcdgen {
namespace {

constexpr char32_t replacement = 0xFFFD;

// The next code point of `s` from `i` (advanced past it); U+FFFD for a malformed, overlong or
// surrogate sequence, which consumes one byte.
char32_t next_code_point(std::string_view s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b = byte(i);
  int length = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
  if (length == 0 || i + length > s.size()) return ++i, replacement;
  char32_t c = length == 1 ? b : b & (0x7F >> length);
  for (int k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return ++i, replacement;
    c = (c << 6) | (byte(i + k) & 0x3F);
  }
  static constexpr char32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
  if (c < least[length] || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) return ++i, replacement;
  i += length;
  return c;
}

void append_utf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

// C0, DEL and C1 controls, and the invisible format characters that reorder or hide text: the
// bidirectional marks, embeddings, overrides and isolates, zero-width characters, the BOM.
bool dropped(char32_t c) {
  return c < 0x20 || (c >= 0x7F && c <= 0x9F) || c == 0x061C || c == 0x180E || (c >= 0x200B && c <= 0x200F) ||
         (c >= 0x2028 && c <= 0x202E) || (c >= 0x2060 && c <= 0x206F) || c == 0xFEFF;
}

// The text's code points with dropped characters removed; line breaks and tabs become one space.
std::u32string visible(const std::string& text) {
  std::u32string out;
  for (std::size_t i = 0; i < text.size();) {
    const char32_t c = next_code_point(text, i);
    if (c == '\n' || c == '\r' || c == '\t' || c == 0x2028 || c == 0x2029) {
      if (!out.empty() && out.back() != ' ') out += U' ';
    } else if (!dropped(c)) {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string markdown_text(const std::string& text) {
  // Inline markup anywhere; the block markers (a heading, list, quote or rule) only at the start,
  // since the text is one line and starts its paragraph or table cell.
  static constexpr std::string_view inline_markup = "\\`*_[]<>|~";
  static constexpr std::string_view block_markers = "#-+=>";
  std::u32string v = visible(text);
  v.erase(0, v.find_first_not_of(U' '));  // four leading spaces would make a code block
  std::size_t digits = 0;
  while (digits < v.size() && v[digits] >= '0' && v[digits] <= '9') ++digits;
  const bool list_marker = digits > 0 && digits < v.size() && (v[digits] == '.' || v[digits] == ')') &&
                           (digits + 1 == v.size() || v[digits + 1] == ' ');
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const char32_t c = v[i];
    const bool ascii = c < 0x80;
    if (ascii && (inline_markup.find(static_cast<char>(c)) != std::string_view::npos ||
                  (i == 0 && block_markers.find(static_cast<char>(c)) != std::string_view::npos) ||
                  (list_marker && i == digits)))
      out += '\\';
    if (c == '&')
      out += "&amp;";  // not the start of an entity such as &#x202E;
    else
      append_utf8(out, c);
  }
  return out;
}

std::string markdown_code(const std::string& text) {
  std::string inner;
  for (const char32_t c : visible(text)) append_utf8(inner, c);
  std::size_t longest = 0, run = 0;
  for (const char c : inner) longest = std::max(longest, run = c == '`' ? run + 1 : 0);
  const std::string fence(longest + 1, '`');
  // A space inside the fence when the text starts or ends with a backtick (CommonMark strips one).
  const bool pad = !inner.empty() && (inner.front() == '`' || inner.back() == '`');
  return fence + (pad ? " " : "") + inner + (pad ? " " : "") + fence;
}

}  // namespace pcdgen
