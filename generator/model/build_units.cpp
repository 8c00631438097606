// The `units` block (spec/units_block.hpp) over the stacked system: a unit per coordinate and
// input. A formation's units are the agent template's, so x1 … xN get x's. The shape
// coordinates that are angles (build_angles.cpp) are compared modulo 2π, so their unit is rad:
// given implicitly, and refused if the block says otherwise.
#include <fmt/format.h>

#include <map>

#include "model/builder.hpp"

namespace pcdgen {
namespace model_building {

void Builder::read_units() {
  std::map<std::string, const UnitSpec*> declared;  // a declared coordinate or input → its entry
  for (const UnitSpec& u : spec_.units) declared[u.name.text] = &u;
  std::map<std::string, const UnitSpec*> template_unit;
  for (const auto* names : {&spec_.s, &spec_.r, &spec_.actuation.inputs})
    for (const Name& n : *names)
      if (const auto it = declared.find(n.text); it != declared.end()) template_unit[n.text] = it->second;
  for (const UnitSpec& u : spec_.units)
    if (!template_unit.count(u.name.text))
      error(u.name.where,
            fmt::format("units: '{}' is not a coordinate or input of the spec{}", u.name.text,
                        spec_.agents.count > 0 ? " (a formation's units name one agent's: x, not x1)" : ""));

  // The stacked name → its template's entry (agent k's copy of x is x<k>).
  std::map<std::string, const UnitSpec*> entry_of;
  for (const auto& [name, entry] : template_unit) {
    if (spec_.agents.count == 0) entry_of[name] = entry;
    for (int k = 1; k <= spec_.agents.count; ++k) entry_of[name + std::to_string(k)] = entry;
  }
  const auto entry = [&](const std::string& name) -> const UnitSpec* {
    const auto it = entry_of.find(name);
    return it == entry_of.end() ? nullptr : it->second;
  };
  const auto unit = [&](const std::string& name) {
    const UnitSpec* e = entry(name);
    return e ? e->unit : std::string();
  };

  model_.q_units.clear();
  for (const auto& c : model_.s) model_.q_units.push_back(unit(c.name));
  for (std::size_t i = 0; i < model_.r.size(); ++i) {
    const UnitSpec* e = entry(model_.r[i].name);
    if (i < model_.r_is_angle.size() && model_.r_is_angle[i]) {
      if (e && e->unit != "rad")
        error(e->where, fmt::format("units: '{}' is an angle (compared modulo 2π), so its unit is rad, not '{}'",
                                    e->name.text, e->unit));
      model_.q_units.emplace_back("rad");
    } else {
      model_.q_units.push_back(e ? e->unit : std::string());
    }
  }
  model_.input_units.clear();
  for (const auto& u : model_.inputs) model_.input_units.push_back(unit(u.name));
}

}  // namespace model_building
}  // namespace pcdgen
