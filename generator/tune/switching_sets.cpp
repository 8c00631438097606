#include "tune/switching_sets.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "spec/diagnostic.hpp"

namespace pcdgen {

namespace {

std::string number(double v) { return fmt::format("{:.10g}", v); }

std::string point_text(const Model& model, const Eigen::VectorXd& r) {
  std::string items;
  for (unsigned i = 0; i < model.nr(); ++i)
    items += fmt::format("{}{}: {}", i ? ", " : "", model.r[i].name, number(r(i)));
  return "{" + items + "}";
}

}  // namespace

std::string spec_with_switching_set(const std::string& source, const Model& model,
                                    const std::vector<Eigen::VectorXd>& points) {
  YAML::Node root = YAML::Load(source);
  YAML::Node set(YAML::NodeType::Sequence);
  for (const Eigen::VectorXd& r : points) {
    YAML::Node point(YAML::NodeType::Map);
    point.SetStyle(YAML::EmitterStyle::Flow);
    for (unsigned i = 0; i < model.nr(); ++i) point[model.r[i].name] = number(r(i));
    set.push_back(point);
  }
  root["control"]["pbsc"]["switching"] = set;
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::string switching_set_fragment(const Model& model, const std::vector<Eigen::VectorXd>& points) {
  std::string out = "    switching:\n";
  for (const Eigen::VectorXd& r : points) out += "      - " + point_text(model, r) + "\n";
  return out;
}

double set_objective(const SwitchingSetRun& run) {
  if (!run.tuned || run.result.best < 0) return HUGE_VAL;
  return run.result.candidates[static_cast<std::size_t>(run.result.best)].objective;
}

std::string switching_sets_markdown(const Model& model, const std::vector<SwitchingSetRun>& runs, int chosen) {
  std::string out =
      "## Switching sets\n\n`pcdgen design`'s D-optimal candidate sets, each generated and certified on its own "
      "(its own D and εv*), then tuned from the spec's gains with the same seed and budget.\n\n"
      "| set | points | log det | D | εv* (spec's gains) | best objective | |\n|---|---|---|---|---|---|---|\n";
  for (const SwitchingSetRun& s : runs) {
    std::string points;
    for (const Eigen::VectorXd& r : s.points) points += (points.empty() ? "" : ", ") + point_text(model, r);
    const std::string state = s.refused           ? "refused: " + escape_control(s.reason)
                              : !s.tuned          ? "no setting: " + escape_control(s.reason)
                              : s.index == chosen ? "**chosen**"
                                                  : "-";
    out += fmt::format("| {} | {} | {:.6g} | {} | {} | {} | {} |\n", s.index, points, s.log_det,
                       s.refused ? "-" : fmt::format("{:.6g}", s.D),
                       s.refused ? "-" : fmt::format("{:.6g}", s.eps_v_bound),
                       s.tuned ? fmt::format("{:.4g}", set_objective(s)) : "-", state);
  }
  return out;
}

nlohmann::json switching_sets_json(const Model& model, const std::vector<SwitchingSetRun>& runs, int chosen) {
  nlohmann::json out = nlohmann::json::array();
  for (const SwitchingSetRun& s : runs) {
    nlohmann::json points = nlohmann::json::array();
    for (const Eigen::VectorXd& r : s.points) {
      nlohmann::json p = nlohmann::json::object();
      for (unsigned i = 0; i < model.nr(); ++i) p[model.r[i].name] = r(i);
      points.push_back(p);
    }
    // Every candidate's PBSC certification for this set: each from this set's own thresholds.
    nlohmann::json candidates = nlohmann::json::array();
    if (s.tuned)
      for (const CandidateRecord& c : s.result.candidates)
        for (const ControllerOutcome& o : c.controllers)
          if (o.controller == "pbsc")
            candidates.push_back({{"index", c.index},
                                  {"objective", c.objective},
                                  {"feasible", c.feasible},
                                  {"D", o.settings.certification.D},
                                  {"eps_v_bound", o.settings.certification.eps_v_bound},
                                  {"delta_m", o.settings.certification.delta_m}});
    out.push_back({{"index", s.index},
                   {"points", points},
                   {"log_det", s.log_det},
                   {"refused", s.refused},
                   {"tuned", s.tuned},
                   {"reason", s.reason},
                   {"D", s.D},
                   {"eps_v_bound", s.eps_v_bound},
                   {"objective", s.tuned ? nlohmann::json(set_objective(s)) : nlohmann::json(nullptr)},
                   {"chosen", s.index == chosen},
                   {"candidates", candidates}});
  }
  return out;
}

}  // namespace pcdgen
