#include "emit/template_renderer.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <stdexcept>

#include "io/install_paths.hpp"
#include "io/text.hpp"

namespace pcdgen {
std::string render_template(const std::string& template_name, const kainjow::mustache::data& data,
                            const std::set<std::string>& keys) {
  const std::string path = template_directory() + "/" + template_name;
  const std::optional<std::string> text = read_file(path);
  if (!text) throw std::runtime_error("cannot read template " + path);
  const std::string& source = *text;
  static const std::regex tag(R"(\{\{\{?\s*([#^]?)\s*([A-Za-z_][A-Za-z0-9_]*)\s*\}?\}\})");
  for (auto it = std::sregex_iterator(source.begin(), source.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[2];
    if (!keys.count(name))
      throw std::runtime_error("template " + path + " uses {{" + name + "}}, which the emitter does not provide");
  }
  kainjow::mustache::mustache tmpl(source);
  if (!tmpl.is_valid()) throw std::runtime_error("template " + path + ": " + tmpl.error_message());
  tmpl.set_custom_escape([](const std::string& s) { return s; });  // we emit code, not HTML
  const std::string rendered = tmpl.render(data);
  if (!tmpl.is_valid()) throw std::runtime_error("template " + path + ": " + tmpl.error_message());
  return rendered;
}

}  // namespace pcdgen
