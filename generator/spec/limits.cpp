#include "spec/limits.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "spec/diagnostic.hpp"

namespace pcdgen {

SpecLimits& spec_limits() {
  static SpecLimits limits;
  return limits;
}

const std::vector<LimitInfo>& limit_table() {
  static const std::vector<LimitInfo> table = {
      {"exponent", "|n| of an integer exponent of a non-number, and numerator and denominator of a rational one",
       &SpecLimits::exponent},
      {"number-exponent", "decimal exponent of a number, written or computed (2^(10^9) has 301029996)",
       &SpecLimits::number_exponent},
      {"number-digits", "significant digits of a numeric literal", &SpecLimits::number_digits},
      {"angle-multiple", "|k| in sin(k*x), cos(k*x), tan(k*x)", &SpecLimits::angle_multiple},
      {"expanded-terms", "terms of one expression once multiplied out (estimated before expanding)",
       &SpecLimits::expanded_terms},
      {"nesting", "nesting depth of an expression (parentheses, unary signs)", &SpecLimits::nesting},
      {"agents", "agents.count", &SpecLimits::agents},
      {"coordinates", "coordinates of the whole system, after stacking the agents", &SpecLimits::coordinates},
      {"spec-size", "MiB of a spec file (a device or pipe that never ends is refused, not read forever)",
       &SpecLimits::spec_size},
  };
  return table;
}

void set_limit(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  std::string known;
  for (const auto& l : limit_table()) known += (known.empty() ? "" : ", ") + l.name;
  if (eq == std::string::npos) throw std::invalid_argument("expected NAME=VALUE (limits: " + known + ")");
  const std::string name = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  for (const auto& l : limit_table()) {
    if (l.name != name) continue;
    std::size_t used = 0;
    long v = 0;
    try {
      v = std::stol(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != value.size() || v < 1)
      throw std::invalid_argument("the value of limit '" + name + "' must be a positive integer");
    spec_limits().*l.field = v;
    return;
  }
  throw std::invalid_argument("unknown limit '" + name + "' (limits: " + known + ")");
}

std::string limit_hint(const std::string& name) {
  for (const auto& l : limit_table())
    if (l.name == name)
      return "(limit " + name + " = " + std::to_string(spec_limits().*l.field) + "; raise it with --limit " + name +
             "=N)";
  return "";
}

std::string read_bounded_file(const std::string& path, const std::string& kind) {
  if (std::filesystem::is_directory(path))
    throw SpecError({path, 0, 0}, "this is a directory, not a " + kind + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SpecError({path, 0, 0}, "cannot open the " + kind + " file");
  const std::size_t limit = static_cast<std::size_t>(spec_limits().spec_size) << 20;
  std::string text;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > limit)
      throw SpecError({path, 0, 0}, "the " + kind + " file is larger than " + std::to_string(spec_limits().spec_size) +
                                        " MiB " + limit_hint("spec-size"));
  }
  if (in.bad()) throw SpecError({path, 0, 0}, "cannot read the " + kind + " file");
  return text;
}

}  // namespace pcdgen
