#pragma once
// The reader of the spec's `units` block: the unit of each coordinate and input, for the
// simulator's self-describing CSV (docs/spec-format.md, docs/cli.md). Which names are
// coordinates or inputs is the model's to check (model/build_units.cpp).
#include <string>
#include <vector>

#include "spec/yaml_reader.hpp"

namespace pcdgen {

std::vector<UnitSpec> read_units_block(const YamlReader& rd, const YAML::Node& node);

// "" or why `unit` is not accepted: 1-32 characters of letters, digits, spaces and ^ * / . ( ) -,
// starting with a letter ("m", "rad", "N m", "m/s^2", "kg m^2").
std::string unit_problem(const std::string& unit);

}  // namespace pcdgen
