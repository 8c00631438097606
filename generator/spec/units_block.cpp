#include "spec/units_block.hpp"

#include <cctype>
#include <set>

namespace pcdgen {

std::string unit_problem(const std::string& unit) {
  if (unit.empty()) return "it is empty";
  if (unit.size() > 32) return "a unit has at most 32 characters";
  if (!std::isalpha(static_cast<unsigned char>(unit[0]))) return "a unit starts with a letter";
  for (const char c : unit)
    if (!std::isalnum(static_cast<unsigned char>(c)) && std::string_view(" ^*/.()-").find(c) == std::string_view::npos)
      return "a unit has only letters, digits, spaces and ^ * / . ( ) -";
  if (unit.back() == ' ') return "a unit does not end in a space";
  return "";
}

std::vector<UnitSpec> read_units_block(const YamlReader& rd, const YAML::Node& node) {
  rd.expect_map(node, "units");
  std::vector<UnitSpec> out;
  std::set<std::string> seen;
  for (const auto& item : node) {
    UnitSpec u;
    u.name = rd.unique_key(item.first, seen, "units");
    u.unit = rd.scalar_text(item.second, "units." + u.name.text);
    u.where = rd.at(item.second);
    if (const std::string problem = unit_problem(u.unit); !problem.empty())
      rd.fail(item.second, "'units." + u.name.text + "' = '" + u.unit + "' is not accepted: " + problem);
    out.push_back(std::move(u));
  }
  return out;
}

}  // namespace pcdgen
