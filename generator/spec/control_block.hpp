#pragma once
// The reader of the spec's `control` block: targets, the potential (an expression or a
// formation), gains, and the PBVC and PBSC settings (Control in spec/spec.hpp).
#include "spec/yaml_reader.hpp"

namespace pcdgen {

Control read_control(const YamlReader& rd, const YAML::Node& n);

}  // namespace pcdgen
