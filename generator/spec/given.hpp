#pragma once
// The runtime's settings structs (runtime/pcdgen/settings.hpp: stop criterion, switching
// thresholds, realism, actuators), as a spec gives them. They travel in this one shape from the
// spec reader through the model and the control terms to the generated header.
#include <set>
#include <string>
#include <string_view>

#include "pcdgen/settings.hpp"
#include "spec/diagnostic.hpp"

namespace pcdgen {

// Settings as the spec gives them, in the runtime's own struct: `value` holds the runtime's
// defaults where a key is absent, `given` the keys the spec wrote (analysis tells a spec's
// threshold from one it computes).
template <class Settings>
struct Given {
  Settings value;
  std::set<std::string, std::less<>> given;
  SourceLocation where;
  bool has(std::string_view key) const { return given.find(key) != given.end(); }
};

}  // namespace pcdgen
