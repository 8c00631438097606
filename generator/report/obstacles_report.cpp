#include "report/obstacles_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>

#include "report/markdown_text.hpp"

namespace pcdgen {
namespace {

// Not a claim of convergence: the searches are numerical, and a trap no start's descent reached is
// not listed, so the sentence says what holds if the list is complete and that it is not proved to be.
std::string almost_every(const NavigationAnalysis& n) {
  return fmt::format(
      "Every critical point found (Newton from {} of {} starts converged, a descent on ϕs from {}) other than "
      "the zeros of ϕs is a saddle or a maximum, whose stable manifold has measure zero. If ϕs has no other "
      "minimum, the closed loop, gradient-like in ϕs, converges from almost every initial state in the free "
      "space, not from every one (a start on a saddle's stable manifold stalls there). The search can miss a "
      "minimum, so this is evidence, not a proof: a trap no start's descent reached is not listed.",
      n.converged, n.starts, n.descent_converged);
}

// Over every point found, not only the twenty listed (docs/obstacles.md).
int spurious_minima(const NavigationAnalysis& n) { return n.spurious_minima; }

std::string convergence_text(const NavigationAnalysis& n) {
  if (spurious_minima(n) > 0)
    return fmt::format(
        "The search found {} minima of ϕs other than its zero: runs that start in their basins stop "
        "there, so convergence to s_d does NOT hold from almost every initial state (a flat face casts such a "
        "trap in its shadow, and a concave corner where two obstacles meet holds one: lower k_o, write a flat "
        "obstacle as a disc, or close the corner). The search is numerical: other minima may exist.",
        spurious_minima(n));
  return almost_every(n);
}

int saddles(const NavigationAnalysis& n) { return n.saddles; }

}  // namespace

nlohmann::json obstacles_json(const Model& model, const NavigationAnalysis& n) {
  const ObstacleSetup& o = *model.control.obstacles;
  nlohmann::json j;
  j["construction"] = "phi_s = phi_0 * (1 + k_o * sum(1/beta))";
  j["gain_k_o"] = o.spec.gain;
  j["sharpness_p"] = o.spec.sharpness;
  j["robot_radius"] = o.spec.robot_radius;
  j["separation"] = o.separation;
  j["position"] = {o.spec.position[0], o.spec.position[1]};
  j["workspace"] = o.spec.workspace;
  nlohmann::json obstacles = nlohmann::json::array();
  for (const auto& d : o.spec.discs)
    obstacles.push_back({{"kind", "disc"}, {"center", d.center}, {"radius", d.radius}});
  for (const auto& p : o.spec.polygons) obstacles.push_back({{"kind", "polygon"}, {"vertices", p.vertices}});
  j["obstacles"] = obstacles;
  nlohmann::json barriers = nlohmann::json::array();
  for (const auto& b : o.barriers) barriers.push_back(b.name);
  j["barriers"] = barriers;
  j["nonnegative"] = {{"status", n.nonnegative}, {"evidence", n.nonnegative_evidence}};
  if (n.zero_set_dimension >= 0) j["nonnegative"]["zero_set_dimension"] = n.zero_set_dimension;
  const std::vector<std::string> names = clearance_names(o);
  nlohmann::json goal;
  for (std::size_t k = 0; k < names.size(); ++k) goal[names[k]] = n.clearance_at_goal[k];
  j["clearance_at_goal"] = goal;
  nlohmann::json cp;
  cp["searched"] = n.searched;
  if (!n.searched) cp["reason"] = n.not_searched_reason;
  cp["method"] =
      "multi-start Newton on grad phi_s = 0 within the workspace (minimal-norm steps, backtracking on |grad phi_s|); "
      "and from the same starts a descent on phi_s within the free space (steps along the Hessian's eigenvectors "
      "scaled by 1/|eigenvalue|, Armijo backtracking) polished by the same Newton";
  cp["starts"] = n.starts;
  cp["converged"] = n.converged;
  cp["descent_converged"] = n.descent_converged;
  cp["descent_new_points"] = n.descent_new;
  cp["saddles"] = saddles(n);
  cp["left_out"] = n.points_left_out;
  cp["translates_not_listed"] = n.translates;
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : n.points) {
    nlohmann::json s, c;
    for (unsigned i = 0; i < model.ns(); ++i) s[model.s[i].name] = p.s[i];
    for (std::size_t k = 0; k < names.size(); ++k) c[names[k]] = p.clearances[k];
    points.push_back({{"s", s},
                      {"phi_s", p.phi},
                      {"gradient_norm", p.gradient_norm},
                      {"hessian_eigenvalues", p.eigenvalues},
                      {"index", p.index},
                      {"degenerate", p.degenerate},
                      {"kind", p.kind},
                      {"found_by", p.found_by},
                      {"clearance", c}});
  }
  cp["points"] = points;
  cp["spurious_minima"] = spurious_minima(n);
  cp["convergence"] = convergence_text(n);
  j["critical_points"] = cp;
  return j;
}

std::string obstacles_markdown(const Model& model, const NavigationAnalysis& n) {
  if (!model.control.obstacles) return "";
  const ObstacleSetup& o = *model.control.obstacles;
  std::ostringstream md;
  md << "## Obstacles\n\n";
  md << fmt::format(
      "ϕs = ϕ₀ · (1 + k_o Σ 1/β) with k_o = {} m over {} barriers ({} discs, {} polygons{}), robot "
      "radius {} m{} (docs/obstacles.md).\n\n",
      o.spec.gain, o.barriers.size(), o.spec.discs.size(), o.spec.polygons.size(),
      o.spec.polygons.empty() ? "" : fmt::format(", smooth maximum p = {} /m", o.spec.sharpness), o.spec.robot_radius,
      o.separation > 0 ? fmt::format(", separation {} m", o.separation) : "");
  md << "- ϕs ≥ 0 with its only zero at s_d: **" << n.nonnegative << "**. " << n.nonnegative_evidence << "\n";
  const std::vector<std::string> names = clearance_names(o);
  md << "- Clearance at the goal:";
  for (std::size_t k = 0; k < names.size(); ++k)
    md << fmt::format(" {} {:.4g} m{}", names[k], n.clearance_at_goal[k], k + 1 < names.size() ? "," : "");
  md << "\n";
  if (!n.searched) {
    md << "- Critical points: not searched (" << n.not_searched_reason << ").\n\n";
    return md.str();
  }
  md << fmt::format(
      "- Critical points of ϕs in the workspace ({} starts in the free space; Newton on ∇ϕs = 0 from each, {} "
      "converged; a descent on ϕs from each, polished by Newton, {} converged, {} points Newton missed): {} "
      "found, {} saddles{}{}.\n\n",
      n.starts, n.converged, n.descent_converged, n.descent_new, n.points.size() + n.points_left_out, saddles(n),
      n.points_left_out ? fmt::format(" ({} more not listed)", n.points_left_out) : "",
      n.translates ? fmt::format("; {} translates of a listed degenerate point not listed", n.translates) : "");
  md << "| kind | index | s | ϕs | least clearance [m] | found by |\n|---|---|---|---|---|---|\n";
  for (const auto& p : n.points) {
    std::string s;
    for (unsigned i = 0; i < model.ns(); ++i) s += fmt::format("{}{} = {:.6g}", i ? ", " : "", model.s[i].name, p.s[i]);
    const double least = p.clearances.empty() ? 0 : *std::min_element(p.clearances.begin(), p.clearances.end());
    md << fmt::format("| {} | {} | {} | {:.6g} | {:.4g} | {} |\n", p.kind, p.index, s, p.phi, least, p.found_by);
  }
  md << "\n" << convergence_text(n) << "\n\n";
  return md.str();
}

}  // namespace pcdgen
