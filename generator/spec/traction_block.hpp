#pragma once
// The reader of the spec's `traction` block (TractionSpec in spec/spec.hpp, docs/spec-format.md).
#include <string>

#include "spec/yaml_reader.hpp"

namespace pcdgen {

// `traction:`; throws SpecError at the offending token.
TractionSpec read_traction_block(const YamlReader& rd, const YAML::Node& node);

// The multiplier of constraint row `row` (0-based) as the traction block names it: lambda1, ….
std::string multiplier_name(unsigned row);

}  // namespace pcdgen
