#include "sim/csv_schema.hpp"

#include <fmt/format.h>

#include <map>
#include <nlohmann/json.hpp>

namespace pcdgen {
namespace {

using Json = nlohmann::json;

struct Column {
  std::string description, unit;
  const char* type = "number";
};

Json field(const std::string& name, const Column& c) {
  Json f = {{"name", name}, {"type", c.type}};
  if (!c.description.empty()) f["description"] = c.description;
  f["unit"] = c.unit.empty() ? Json(nullptr) : Json(c.unit);
  return f;
}

// An input's joint velocity (the entry of Bᵀq̇): rad/s behind a torque, m/s behind a force.
std::string joint_velocity_unit(const std::string& input_unit) {
  if (input_unit == "N m" || input_unit == "N*m" || input_unit == "Nm") return "rad/s";
  if (input_unit == "N") return "m/s";
  return "";
}

std::map<std::string, Column> known_columns(const CsvColumnUnits& u) {
  std::map<std::string, Column> out;
  out["t"] = {"time", "s"};
  const std::size_t n = u.coordinates.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& q = u.coordinates[i];
    const std::string& unit = i < u.coordinate_units.size() ? u.coordinate_units[i] : std::string();
    const char* kind = i < u.ns ? "constrained coordinate s" : "shape coordinate r";
    out[q] = {fmt::format("{} (measured by the plant)", kind), unit};
    out["d" + q] = {fmt::format("velocity of {}", q), per_second(unit)};
    out["tau_" + q] = {fmt::format("generalized force on {} from the applied inputs, τ(q, u)", q),
                       generalized_force_unit(unit)};
  }
  for (std::size_t i = 0; i < n - u.ns; ++i) {
    const std::string& unit = u.ns + i < u.coordinate_units.size() ? u.coordinate_units[u.ns + i] : std::string();
    out[fmt::format("ur{}", i + 1)] = {
        fmt::format("shape control ur on {} (eq. 19), a generalized force", u.coordinates[u.ns + i]),
        generalized_force_unit(unit)};
  }
  for (std::size_t i = 0; i < u.inputs.size(); ++i) {
    const std::string& name = u.inputs[i];
    const std::string& unit = i < u.input_units.size() ? u.input_units[i] : std::string();
    out[name] = {"applied input (after the actuator model)", unit};
    out["u_cmd_" + name] = {"commanded input, held over the sample that starts at the row", unit};
    out["omega_" + name] = {"the input's joint velocity, the entry of Bᵀq̇ the torque-speed limit acts on",
                            joint_velocity_unit(unit)};
  }
  out["phi_s"] = {"navigation potential ϕs(s) (Sec. IV-A); its unit is the gains'", ""};
  out["kappa_s"] = {"locked kinetic energy κs = ½ νsᵀ Hs νs", ""};
  out["V_s"] = {"Lyapunov function V_s = κs + ϕs", ""};
  out["sigma"] = {
      "supervisor mode: PBVC 1 while tracking ro(t), 0 after the stop; PBSC the switching index, -1 after the "
      "final switch to r_d",
      "", "integer"};
  return out;
}

}  // namespace

std::string per_second(const std::string& unit) {
  if (unit.empty()) return "";
  const bool simple = unit.find_first_of(" */^") == std::string::npos;
  return simple ? unit + "/s" : "(" + unit + ")/s";
}

std::string generalized_force_unit(const std::string& unit) {
  if (unit == "m") return "N";
  if (unit == "rad") return "N m";
  return "";
}

std::string csv_table_schema(const CsvColumnUnits& units, std::string_view header) {
  if (!header.empty() && header.back() == '\n') header.remove_suffix(1);
  const std::map<std::string, Column> known = known_columns(units);
  Json fields = Json::array();
  std::size_t start = 0;
  while (start <= header.size()) {
    const std::size_t comma = std::min(header.find(',', start), header.size());
    const std::string name(header.substr(start, comma - start));
    Column c;
    if (const auto it = known.find(name); it != known.end()) {
      c = it->second;
    } else if (name.rfind("nu_s", 0) == 0) {
      c = {fmt::format("locked velocity νs along column {} of Ds (ṡ = Ds νs)", name.substr(4)), ""};
    } else if (name.rfind("us", 0) == 0) {
      c = {fmt::format("locked-system control us, component {} (eq. 19)", name.substr(2)), ""};
    }
    fields.push_back(field(name, c));
    start = comma + 1;
  }
  const Json schema = {{"fields", fields},
                       {"missingValues", Json::array()},
                       {"description",
                        "pcdgen simulate: one row per control sample; numbers are shortest "
                        "round-trip decimals, non-finite ones written inf, -inf, nan"}};
  return schema.dump(2) + "\n";
}

}  // namespace pcdgen
