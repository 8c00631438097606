#include "spec/yaml_reader.hpp"

namespace pcdgen {

// Levenshtein distance, for "did you mean" hints on unknown keys.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

const char* kind_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Null:
      return "empty";
    default:
      return "undefined";
  }
}

namespace {

// `uncertain: [lower, upper]` (absolute bounds) or `uncertain: f` (relative, 0 < f < 1).
ParameterUncertainty read_uncertainty(const YamlReader& rd, const YAML::Node& n, const std::string& what) {
  ParameterUncertainty u;
  u.where = rd.at(n);
  if (n.IsSequence()) {
    if (n.size() != 2)
      rd.fail(n, "'" + what + "' is [lower, upper] or a fraction, not a list of " + std::to_string(n.size()));
    u.lower = rd.number(n[0], what + "[0]");
    u.upper = rd.number(n[1], what + "[1]");
    if (!(u.lower < u.upper)) rd.fail(n, "'" + what + "' needs lower < upper");
    return u;
  }
  u.relative = true;
  u.fraction = rd.number(n, what);
  if (!(u.fraction > 0 && u.fraction < 1))
    rd.fail(n, "'" + what + "' as a fraction must lie in (0, 1): the value ± that share of itself");
  return u;
}

}  // namespace

void read_parameters(const YamlReader& rd, const YAML::Node& n, std::vector<Parameter>& out, const std::string& what) {
  rd.expect_map(n, what);
  const bool may_be_uncertain = what == "parameters";
  std::set<std::string> seen;
  for (const auto& item : n) {
    Parameter p;
    p.name = rd.name(item.first, what + " name");
    if (!seen.insert(p.name.text).second) rd.fail(item.first, "parameter '" + p.name.text + "' is declared twice");
    const std::string key = what + "." + p.name.text;
    if (item.second.IsMap()) {
      if (may_be_uncertain)
        rd.check_keys(item.second, {"value", "unit", "description", "uncertain", "spread"}, "'" + key + "'");
      else
        rd.check_keys(item.second, {"value", "unit", "description"}, "'" + key + "'");
      if (!item.second["value"]) rd.fail(item.second, "'" + key + "' needs a 'value'");
      p.value = rd.number(item.second["value"], key + ".value");
      if (item.second["unit"]) p.unit = rd.scalar_text(item.second["unit"], key + ".unit");
      if (item.second["description"]) p.description = rd.scalar_text(item.second["description"], key + ".description");
      if (item.second["uncertain"]) p.uncertain = read_uncertainty(rd, item.second["uncertain"], key + ".uncertain");
      if (const auto spread = item.second["spread"]) {
        const std::string text = rd.scalar_text(spread, key + ".spread");
        if (text != "true" && text != "false")
          rd.fail(spread, "'" + key + ".spread' must be true or false, not '" + text + "'");
        p.spread = text == "true";
      }
    } else {
      p.value = rd.number(item.second, key);
    }
    out.push_back(std::move(p));
  }
}

}  // namespace pcdgen
