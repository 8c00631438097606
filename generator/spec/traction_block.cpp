#include "spec/traction_block.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "spec/spec_reader.hpp"
#include "spec/yaml_reader.hpp"

namespace pcdgen {
namespace {

// μ: a finite number in (0, 10]; rubber on dry concrete is about 1, no tyre reaches 10.
double friction_coefficient(const YamlReader& rd, const YAML::Node& n, const std::string& what) {
  const double v = rd.number(n, what);
  if (!(v > 0) || v > 10)
    rd.fail(n, "'" + what + "' = " + rd.scalar_text(n, what) + " is not a friction coefficient (0 < μ ≤ 10)");
  return v;
}

TractionContact read_contact(const YamlReader& rd, const YAML::Node& key, const YAML::Node& n) {
  TractionContact c;
  c.name = {rd.scalar_text(key, "traction.contacts key"), rd.at(key)};
  if (const std::string problem = name_problem(c.name.text); !problem.empty())
    rd.fail(key, "bad contact name '" + c.name.text + "' in traction.contacts: " + problem);
  const std::string what = "traction.contacts." + c.name.text;
  rd.expect_map(n, what);
  rd.check_keys(n, {"force", "mu", "normal"}, "'" + what + "'");
  if (!n["normal"]) rd.fail(key, "'" + what + "' needs 'normal' (the normal force N on that contact)");
  if (!n["force"]) rd.fail(key, "'" + what + "' needs 'force' (the force the contact has to transmit)");
  c.normal = rd.expr(n["normal"], what + ".normal");
  const YAML::Node force = n["force"];
  if (force.IsSequence()) {
    if (force.size() == 0 || force.size() > 3)
      rd.fail(force, "'" + what + ".force' has " + std::to_string(force.size()) +
                         " components; give 1 to 3 along orthogonal directions");
    for (const auto& f : force) c.force.push_back(rd.expr(f, what + ".force"));
  } else {
    c.force.push_back(rd.expr(force, what + ".force"));
  }
  if (n["mu"]) c.mu = friction_coefficient(rd, n["mu"], what + ".mu");
  return c;
}

}  // namespace

std::string multiplier_name(unsigned row) { return "lambda" + std::to_string(row + 1); }

TractionSpec read_traction_block(const YamlReader& rd, const YAML::Node& node) {
  TractionSpec out;
  out.present = true;
  out.where = rd.at(node);
  rd.expect_map(node, "traction");
  rd.check_keys(node, {"command_margin", "contacts", "mu"}, "'traction'");
  if (!node["mu"]) rd.fail(node, "'traction' needs 'mu' (the coefficient of static friction)");
  out.mu = friction_coefficient(rd, node["mu"], "traction.mu");
  if (const YAML::Node margin = node["command_margin"]) {
    out.command_margin = rd.number(margin, "traction.command_margin");
    if (!(out.command_margin > 0) || out.command_margin > 1)
      rd.fail(margin, "'traction.command_margin' = " + rd.scalar_text(margin, "traction.command_margin") +
                          " is not a fraction of μN in (0, 1]");
  }
  const YAML::Node contacts = node["contacts"];
  if (!contacts) rd.fail(node, "'traction' needs 'contacts' (name: {normal: N, force: F} per wheel or contact)");
  rd.expect_map(contacts, "traction.contacts");
  if (contacts.size() == 0) rd.fail(contacts, "'traction.contacts' is empty");
  for (const auto& item : contacts) out.contacts.push_back(read_contact(rd, item.first, item.second));
  return out;
}

}  // namespace pcdgen
