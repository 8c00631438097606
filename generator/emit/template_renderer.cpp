#include "emit/template_renderer.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>
#include <stdexcept>
#include <string_view>

#include "io/install_paths.hpp"
#include "io/text.hpp"

namespace pcdgen {
namespace {

// A variable or section tag at `at`: `{{name}}`, `{{{name}}}`, `{{#name}}` or `{{^name}}`, spaces
// allowed inside; its name and where it ends. Closing tags and comments are no keys.
struct Tag {
  std::string name;
  std::size_t end;
};

std::optional<Tag> tag_at(const std::string& s, std::size_t at) {
  // ASCII classes, whatever the locale.
  const auto space = [&](std::size_t& i) {
    while (i < s.size() && std::string_view(" \t\n\v\f\r").find(s[i]) != std::string_view::npos) ++i;
  };
  const auto is = [&](std::size_t i, char c) { return i < s.size() && s[i] == c; };
  if (!is(at, '{') || !is(at + 1, '{')) return std::nullopt;
  std::size_t i = at + 2;
  if (is(i, '{')) ++i;
  space(i);
  if (is(i, '#') || is(i, '^')) ++i;
  space(i);
  const std::size_t first = i;
  const auto letter = [&](std::size_t k) {
    return k < s.size() && ((s[k] >= 'A' && s[k] <= 'Z') || (s[k] >= 'a' && s[k] <= 'z') || s[k] == '_');
  };
  const auto digit = [&](std::size_t k) { return k < s.size() && s[k] >= '0' && s[k] <= '9'; };
  if (!letter(i)) return std::nullopt;
  while (letter(i) || digit(i)) ++i;
  const std::size_t last = i;
  space(i);
  if (!is(i, '}') || !is(i + 1, '}')) return std::nullopt;
  return Tag{s.substr(first, last - first), is(i + 2, '}') ? i + 3 : i + 2};
}

}  // namespace

std::string render_template(const std::string& template_name, const kainjow::mustache::data& data,
                            const std::set<std::string>& keys) {
  const std::string path = template_directory() + "/" + template_name;
  const std::optional<std::string> text = read_file(path);
  if (!text) throw std::runtime_error("cannot read template " + path);
  const std::string& source = *text;
  for (std::size_t at = source.find("{{"); at != std::string::npos;) {
    const auto tag = tag_at(source, at);
    if (tag && !keys.count(tag->name))
      throw std::runtime_error("template " + path + " uses {{" + tag->name + "}}, which the emitter does not provide");
    at = source.find("{{", tag ? tag->end : at + 1);
  }
  kainjow::mustache::mustache tmpl(source);
  if (!tmpl.is_valid()) throw std::runtime_error("template " + path + ": " + tmpl.error_message());
  tmpl.set_custom_escape([](const std::string& s) { return s; });  // we emit code, not HTML
  const std::string rendered = tmpl.render(data);
  if (!tmpl.is_valid()) throw std::runtime_error("template " + path + ": " + tmpl.error_message());
  return rendered;
}

}  // namespace pcdgen
