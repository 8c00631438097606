#include "spec/control_block.hpp"

#include "spec/limits.hpp"
#include "spec/obstacles_block.hpp"

namespace pcdgen {
namespace {

std::map<std::string, ExprText> read_r_values(const YamlReader& rd, const YAML::Node& n, const std::string& what) {
  rd.expect_map(n, what);
  std::map<std::string, ExprText> out;
  std::set<std::string> seen;
  for (const auto& item : n) {
    const Name key = rd.unique_key(item.first, seen, what);
    out.emplace(key.text, rd.expr(item.second, what + "." + key.text));
  }
  return out;
}

// A controller's own gains: scalar overrides in the parameter form, and bs, kp, kd also as a list
// with one value per coordinate, as control.gains takes them.
void read_controller_gains(const YamlReader& rd, const YAML::Node& n, std::vector<Parameter>& scalars,
                           std::map<std::string, GainList>& lists, const std::string& what) {
  rd.expect_map(n, what);
  std::set<std::string> seen;
  for (const auto& item : n) {
    const Name key = rd.unique_key(item.first, seen, what);
    if (!item.second.IsSequence()) {
      Parameter p;
      p.name = key;
      const std::string entry = what + "." + key.text;
      if (item.second.IsMap()) {
        rd.check_keys(item.second, {"value", "unit", "description"}, "'" + entry + "'");
        if (!item.second["value"]) rd.fail(item.second, "'" + entry + "' needs a 'value'");
        p.value = rd.number(item.second["value"], entry + ".value");
        if (item.second["unit"]) p.unit = rd.scalar_text(item.second["unit"], entry + ".unit");
        if (item.second["description"])
          p.description = rd.scalar_text(item.second["description"], entry + ".description");
      } else {
        p.value = rd.number(item.second, entry);
      }
      scalars.push_back(std::move(p));
      continue;
    }
    if (key.text != "bs" && key.text != "kp" && key.text != "kd")
      rd.fail(item.second,
              "'" + what + "." + key.text + "' is a list: only bs, kp and kd take one value per coordinate");
    GainList list;
    list.where = rd.at(item.second);
    for (const auto& v : item.second) {
      list.values.push_back(rd.number(v, what + "." + key.text));
      list.entries.push_back(rd.at(v));
    }
    lists[key.text] = std::move(list);
  }
}

Formation read_formation(const YamlReader& rd, const YAML::Node& n) {
  const std::string what = "control.potential.formation";
  rd.expect_map(n, what);
  rd.check_keys(n, {"graph", "gain", "position", "offsets"}, "'" + what + "'");
  Formation f;
  f.where = rd.at(n);
  for (const char* key : {"graph", "gain", "position", "offsets"})
    if (!n[key]) rd.fail(n, "'" + what + "' needs '" + key + "'");
  const YAML::Node graph = n["graph"];
  if (graph.IsSequence()) {
    f.graph = "edges";
    for (const auto& e : graph) {
      rd.expect_list(e, what + ".graph edge");
      if (e.size() != 2) rd.fail(e, "a graph edge is a pair [i, j] of agent numbers");
      f.edges.emplace_back(rd.integer(e[0], what + ".graph"), rd.integer(e[1], what + ".graph"));
    }
  } else {
    f.graph = rd.scalar_text(graph, what + ".graph");
    if (f.graph != "ring" && f.graph != "complete" && f.graph != "path")
      rd.fail(graph, "unknown graph '" + f.graph + "': use ring, complete, path, or a list of edges [[i, j], ...]");
  }
  f.gain = rd.expr(n["gain"], what + ".gain");
  f.position = rd.names(n["position"], what + ".position");
  rd.expect_list(n["offsets"], what + ".offsets");
  for (const auto& row : n["offsets"]) {
    f.offsets.push_back(rd.exprs(row, what + ".offsets"));
    if (f.offsets.back().size() != f.position.size())
      rd.fail(row, "each offset has one entry per position coordinate (" + std::to_string(f.position.size()) + ")");
  }
  return f;
}

}  // namespace

Control read_control(const YamlReader& rd, const YAML::Node& n) {
  rd.expect_map(n, "control");
  rd.check_keys(n, {"target", "free", "potential", "gains", "pbvc", "pbsc", "obstacles"}, "'control'");
  Control c;
  c.present = true;
  c.where = rd.at(n);
  if (n["target"]) c.target = rd.values_by_name(n["target"], "control.target");
  if (n["free"]) c.free = rd.names(n["free"], "control.free");
  if (n["obstacles"]) c.obstacles = read_obstacles_block(rd, n["obstacles"]);
  if (const auto pot = n["potential"]) {
    if (pot.IsMap()) {
      rd.check_keys(pot, {"formation"}, "'control.potential'");
      if (!pot["formation"]) rd.fail(pot, "'control.potential' mapping needs 'formation'");
      c.formation = read_formation(rd, pot["formation"]);
    } else {
      c.potential = rd.expr(pot, "control.potential");
    }
  }
  if (const auto gains = n["gains"]) {
    rd.expect_map(gains, "control.gains");
    std::set<std::string> seen;
    for (const auto& item : gains) {
      const Name key = rd.unique_key(item.first, seen, "control.gains");
      if (item.second.IsSequence()) {
        std::vector<double> values;
        for (const auto& v : item.second) values.push_back(rd.number(v, "control.gains." + key.text));
        c.gain_lists[key.text] = values;
      } else {
        c.gains.push_back({key, rd.number(item.second, "control.gains." + key.text), "", "", std::nullopt});
      }
    }
  }
  if (const auto v = n["pbvc"]) {
    rd.expect_map(v, "control.pbvc");
    rd.check_keys(v, {"profile", "target", "stop", "gains"}, "'control.pbvc'");
    if (v["gains"]) read_controller_gains(rd, v["gains"], c.pbvc.gains, c.pbvc.gain_lists, "control.pbvc.gains");
    c.pbvc.present = true;
    c.pbvc.where = rd.at(v);
    if (v["profile"]) c.pbvc.profile = read_r_values(rd, v["profile"], "control.pbvc.profile");
    if (v["target"]) c.pbvc.target = rd.values_by_name(v["target"], "control.pbvc.target");
    if (v["stop"]) read_number_fields(rd, v["stop"], "control.pbvc.stop", stop_fields, c.pbvc.stop);
  }
  if (const auto w = n["pbsc"]) {
    read_number_fields(rd, w, "control.pbsc", switching_fields, c.pbsc.thresholds, {"switching", "target", "stop"},
                       {"settle", "gains"});
    if (w["gains"]) read_controller_gains(rd, w["gains"], c.pbsc.gains, c.pbsc.gain_lists, "control.pbsc.gains");
    c.pbsc.present = true;
    c.pbsc.where = rd.at(w);
    if (w["switching"]) {
      rd.expect_list(w["switching"], "control.pbsc.switching");
      for (const auto& item : w["switching"])
        c.pbsc.switching.push_back(read_r_values(rd, item, "control.pbsc.switching"));
    }
    if (w["target"]) c.pbsc.target = rd.values_by_name(w["target"], "control.pbsc.target");
    if (w["stop"]) read_number_fields(rd, w["stop"], "control.pbsc.stop", stop_fields, c.pbsc.stop);
    if (const auto settle = w["settle"]) {
      const std::string text = rd.scalar_text(settle, "control.pbsc.settle");
      if (text != "true" && text != "false")
        rd.fail(settle, "'control.pbsc.settle' must be true or false, not '" + text + "'");
      c.pbsc.thresholds.value.settle = text == "true";
      c.pbsc.thresholds.given.insert("settle");
    }
  }
  return c;
}

}  // namespace pcdgen
