#pragma once
// Mustache rendering (kainjow) that fails hard: every tag in a template must be provided by the
// data, and a template that does not parse is an error, never an empty or partial file.
#include <kainjow/mustache.hpp>
#include <set>
#include <string>

namespace pcdgen {

// `keys` lists every key the data provides at any depth; a tag naming anything else is an error
// (kainjow would silently render it empty).
std::string render_template(const std::string& template_name, const kainjow::mustache::data& data,
                            const std::set<std::string>& keys);

}  // namespace pcdgen
