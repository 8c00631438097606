#include "report/zero_set_format.hpp"

#include <fmt/format.h>

#include "io/text.hpp"
#include "report/expression_format.hpp"

namespace pcdgen {
namespace {

std::string prefix(const ZeroSet& z) { return z.label.empty() ? "" : z.label + ": "; }

}  // namespace

std::string zero_sets_cell(const std::vector<ZeroSet>& sets) {
  std::vector<std::string> parts;
  for (const auto& z : sets) {
    if (z.status == ZeroSetStatus::not_computed) {
      parts.push_back(prefix(z) + "not computed (" + z.reason + ")");
      continue;
    }
    for (const auto& c : z.components) parts.push_back(prefix(z) + joined(c.equations, ", "));
  }
  if (parts.empty()) return "none";
  if (parts.size() > 6) {
    const std::size_t more = parts.size() - 6;
    parts.resize(6);
    parts.push_back(fmt::format("{} more (see below)", more));
  }
  return joined(parts, "; ");
}

std::string zero_sets_details(const std::string& what, const std::vector<ZeroSet>& sets) {
  std::string md;
  for (const auto& z : sets) {
    const std::string head = what + (z.label.empty() ? "" : " (" + z.label + ")");
    if (z.status != ZeroSetStatus::computed) {
      if (z.status == ZeroSetStatus::not_computed) md += fmt::format("- {}: **not computed**: {}.\n", head, z.reason);
      continue;
    }
    for (const auto& c : z.components) {
      md += fmt::format("- {}: `{}`, dimension {}", head, joined(c.equations, ", "), c.dimension);
      if (c.dimension == 0)
        md += c.real_points.empty() ? "; real points not located" : "; real points " + joined(c.real_points, "; ");
      md += fmt::format("; inside the bounds: {}; {}{}", c.in_bounds, c.confirmed ? "confirmed: " : "", c.check);
      if (!c.undecided.empty()) md += "; not decided: " + joined(c.undecided, "; ");
      md += ".\n";
    }
    if (!z.reason.empty() && !z.components.empty()) md += fmt::format("- {}: {}.\n", head, z.reason);
  }
  return md;
}

nlohmann::json zero_sets_json(const std::vector<ZeroSet>& sets) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& z : sets) {
    nlohmann::json components = nlohmann::json::array();
    for (const auto& c : z.components) {
      nlohmann::json ideal = nlohmann::json::array();
      for (const auto& g : c.ideal) ideal.push_back(sympy_text(g));
      components.push_back({{"equations", c.equations},
                            {"ideal", ideal},
                            {"dimension", c.dimension},
                            {"real_points", c.real_points},
                            {"inside_bounds", c.in_bounds},
                            {"confirmed", c.confirmed},
                            {"check", c.check},
                            {"undecided", c.undecided}});
    }
    out.push_back(
        {{"block", z.label}, {"status", status_text(z.status)}, {"reason", z.reason}, {"components", components}});
  }
  return out;
}

}  // namespace pcdgen
