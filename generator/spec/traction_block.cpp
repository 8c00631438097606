#include "spec/traction_block.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "spec/spec_reader.hpp"

namespace pcdgen {
namespace {

// The block's own small reader: the spec reader's rules (known keys, finite numbers, plain
// identifiers, non-empty expressions), each error at the offending token.
class BlockReader {
 public:
  explicit BlockReader(const std::string& file) : file_(file) {}

  SourceLocation at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.line < 0) return {file_, 0, 0};
    return {file_, m.line + 1, m.column + 1};
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& message) const { throw SpecError(at(n), message); }

  void expect_map(const YAML::Node& n, const std::string& what) const {
    if (!n.IsMap()) fail(n, "'" + what + "' must be a mapping");
  }
  std::string scalar(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, "'" + what + "' must be a scalar");
    return n.Scalar();
  }
  void check_keys(const YAML::Node& n, const std::set<std::string>& allowed, const std::string& what) const {
    std::set<std::string> seen;
    for (const auto& item : n) {
      const std::string key = scalar(item.first, what + " key");
      if (!seen.insert(key).second) fail(item.first, "key '" + key + "' appears twice in '" + what + "'");
      if (allowed.count(key)) continue;
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(item.first, "unknown key '" + key + "' in '" + what + "'; allowed: " + list);
    }
  }
  // μ: a finite number in (0, 10]; rubber on dry concrete is about 1, no tyre reaches 10.
  double mu(const YAML::Node& n, const std::string& what) const {
    const std::string text = scalar(n, what);
    std::istringstream in(text);
    double v = 0;
    in >> v;
    if (in.fail() || !in.eof() || !std::isfinite(v))
      fail(n, "'" + what + "' must be a finite number, not '" + text + "'");
    if (!(v > 0) || v > 10) fail(n, "'" + what + "' = " + text + " is not a friction coefficient (0 < μ ≤ 10)");
    return v;
  }
  ExprText expr(const YAML::Node& n, const std::string& what) const {
    ExprText out{scalar(n, what), at(n), {}};
    while (!out.text.empty() && std::isspace(static_cast<unsigned char>(out.text.back()))) out.text.pop_back();
    if (out.text.empty()) fail(n, "'" + what + "' is an empty expression");
    // A quoted scalar's text starts after its quote (block scalars keep the node's location).
    if (n.Tag() == "!" && out.where.column > 0) out.where = out.where.shifted(1);
    return out;
  }

 private:
  const std::string& file_;
};

TractionContact read_contact(const BlockReader& rd, const YAML::Node& key, const YAML::Node& n) {
  TractionContact c;
  c.name = {rd.scalar(key, "traction.contacts key"), rd.at(key)};
  if (const std::string problem = name_problem(c.name.text); !problem.empty())
    rd.fail(key, "bad contact name '" + c.name.text + "' in traction.contacts: " + problem);
  const std::string what = "traction.contacts." + c.name.text;
  rd.expect_map(n, what);
  rd.check_keys(n, {"normal", "force", "mu"}, what);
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
  if (n["mu"]) c.mu = rd.mu(n["mu"], what + ".mu");
  return c;
}

}  // namespace

std::string multiplier_name(unsigned row) { return "lambda" + std::to_string(row + 1); }

TractionSpec read_traction_block(const YAML::Node& node, const std::string& file) {
  const BlockReader rd(file);
  TractionSpec out;
  out.present = true;
  out.where = rd.at(node);
  rd.expect_map(node, "traction");
  rd.check_keys(node, {"mu", "contacts"}, "traction");
  if (!node["mu"]) rd.fail(node, "'traction' needs 'mu' (the coefficient of static friction)");
  out.mu = rd.mu(node["mu"], "traction.mu");
  const YAML::Node contacts = node["contacts"];
  if (!contacts) rd.fail(node, "'traction' needs 'contacts' (name: {normal: N, force: F} per wheel or contact)");
  rd.expect_map(contacts, "traction.contacts");
  if (contacts.size() == 0) rd.fail(contacts, "'traction.contacts' is empty");
  for (const auto& item : contacts) out.contacts.push_back(read_contact(rd, item.first, item.second));
  return out;
}

}  // namespace pcdgen
