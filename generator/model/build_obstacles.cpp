// control.obstacles (docs/obstacles.md): the barrier factor that multiplies the spec's ϕs, and
// the spec errors that make it meaningless: a goal or an initial position inside an (inflated)
// obstacle, robots overlapping at the start or in the goal formation.
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "model/builder.hpp"

namespace pcdgen {
namespace model_building {
namespace {

double obstacle_value(const ex& e, const GiNaC::exmap& values) {
  const ex v = e.subs(values).evalf();
  return GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double() : std::nan("");
}

std::string obstacle_name(const ObstacleSetup& o, std::size_t k) {
  return k < o.spec.discs.size() ? fmt::format("disc {}", k + 1)
                                 : fmt::format("polygon {}", k - o.spec.discs.size() + 1);
}

SourceLocation obstacle_where(const ObstacleSetup& o, std::size_t k) {
  return k < o.spec.discs.size() ? o.spec.discs[k].where : o.spec.polygons[k - o.spec.discs.size()].where;
}

}  // namespace

void Builder::obstacle_potential(const ObstaclesSpec& spec) {
  ControlGoal& goal = model_.control;
  ObstacleSetup o;
  o.spec = spec;
  std::array<unsigned, 2> local{};
  for (int c = 0; c < 2; ++c) {
    unsigned j = 0;
    while (j < t_.s.size() && t_.s[j].name != spec.position[c]) ++j;
    if (j == t_.s.size()) {
      error(spec.position_where, fmt::format("control.obstacles.position: '{}' is not a constrained coordinate (s) "
                                             "of the {}model",
                                             spec.position[c], model_.agent_count > 0 ? "agent " : ""));
      return;
    }
    local[c] = j;
  }
  const unsigned per_agent = static_cast<unsigned>(t_.s.size());
  const int robots = std::max(1, model_.agent_count);
  for (int k = 0; k < robots; ++k) o.position.push_back({k * per_agent + local[0], k * per_agent + local[1]});
  const double rho = spec.robot_radius;
  if (spec.separation && robots < 2) {
    error(spec.separation_where, "control.obstacles.separation needs two or more robots (agents.count)");
    return;
  }
  if (robots >= 2) o.separation = spec.separation.value_or(2 * rho);
  if (spec.separation && *spec.separation < 2 * rho) {
    error(spec.separation_where, fmt::format("control.obstacles.separation {} is below two robot radii ({}): the "
                                             "bodies could overlap",
                                             *spec.separation, 2 * rho));
    return;
  }
  // exp(p·h) of the polygons' smooth maximum must stay finite over the workspace (e^300 ≈ 1e130).
  const auto& box = spec.workspace;
  const double extent = std::hypot(box[0][1] - box[0][0], box[1][1] - box[1][0]);
  if (!spec.polygons.empty() && spec.sharpness * (extent + rho) > 300)
    error(spec.where, fmt::format("control.obstacles.sharpness {} times the workspace's diagonal {:.4g} m is beyond "
                                  "300: exp(p·h) would overflow; lower the sharpness",
                                  spec.sharpness, extent));

  // Each robot's goal must be known and free: ϕ₀ vanishes there, so the factor's poles must not.
  const GiNaC::exmap values = model_.parameter_values();
  const bool has_obstacles = !spec.discs.empty() || !spec.polygons.empty();
  for (int k = 0; k < robots && has_obstacles; ++k) {
    const auto [i, j] = o.position[k];
    if (!goal.target_given[i] || !goal.target_given[j]) {
      error(spec.where, fmt::format("control.obstacles: robot {}'s goal position ({}, {}) is not in control.target; "
                                    "the obstacles' barriers need a potential whose zero is one known goal",
                                    k + 1, model_.s[i].name, model_.s[j].name));
      return;
    }
  }
  std::vector<double> at_goal(model_.ns(), 0);
  for (unsigned i = 0; i < model_.ns(); ++i) at_goal[i] = obstacle_value(goal.target[i], values);
  if (has_obstacles) {
    const std::vector<double> c = clearances(o, at_goal.data());
    for (std::size_t k = 0; k < spec.discs.size() + spec.polygons.size(); ++k)
      if (!(c[k] > 0))
        error(obstacle_where(o, k), fmt::format("the goal lies in {} of control.obstacles (the robot's clearance "
                                                "there is {:.4g} m)",
                                                obstacle_name(o, k), c[k]));
    for (int k = 0; k < robots; ++k)
      for (int c2 = 0; c2 < 2; ++c2) {
        const double v = at_goal[o.position[k][c2]];
        if (!(v > box[c2][0] && v < box[c2][1]))
          error(spec.workspace_where, fmt::format("robot {}'s goal {} = {:.4g} is outside control.obstacles.workspace",
                                                  k + 1, model_.s[o.position[k][c2]].name, v));
      }
  }
  // The goal formation keeps the separation: the relative positions the potential asks for.
  if (o.separation > 0) {
    std::vector<std::array<double, 2>> where(robots);
    bool known = true;
    if (spec_.control.formation && spec_.control.formation->offsets.size() == static_cast<std::size_t>(robots)) {
      const SymbolTable table = constants_table();
      std::array<unsigned, 2> in_offset{};
      const auto& f = *spec_.control.formation;
      for (int c = 0; c < 2; ++c) {
        std::size_t m = 0;
        while (m < f.position.size() && f.position[m].text != spec.position[c]) ++m;
        known &= m < f.position.size();
        in_offset[c] = static_cast<unsigned>(m);
      }
      for (int k = 0; k < robots && known; ++k)
        for (int c = 0; c < 2 && known; ++c) {
          const std::optional<double> v = constant(f.offsets[k][in_offset[c]], table);
          known &= v.has_value();
          if (v) where[k][c] = *v;
        }
    } else {
      for (int k = 0; k < robots; ++k) {
        known &= goal.target_given[o.position[k][0]] && goal.target_given[o.position[k][1]];
        where[k] = {at_goal[o.position[k][0]], at_goal[o.position[k][1]]};
      }
    }
    for (int a = 0; a < robots && known; ++a)
      for (int b = a + 1; b < robots; ++b) {
        const double d = std::hypot(where[a][0] - where[b][0], where[a][1] - where[b][1]);
        if (!(d > o.separation))
          error(spec.separation_where.line > 0 ? spec.separation_where : spec.where,
                fmt::format("the goal formation puts robots {} and {} {:.4g} m apart, within the separation {:.4g} m",
                            a + 1, b + 1, d, o.separation));
      }
  }
  if (!errors_.empty()) return;

  // The barriers, each ≈ the distance to its boundary near it [m], so k_o is a length.
  const ex gain = obstacle_rational(spec.gain);
  ex sum = 0;
  const ex r_body = obstacle_rational(rho);
  for (std::size_t d = 0; d < spec.discs.size(); ++d) {
    const auto& disc = spec.discs[d];
    const ex radius = obstacle_rational(disc.radius) + r_body;
    for (int k = 0; k < robots; ++k) {
      const ex x = model_.s[o.position[k][0]].symbol - obstacle_rational(disc.center[0]);
      const ex y = model_.s[o.position[k][1]].symbol - obstacle_rational(disc.center[1]);
      const ex beta = (x * x + y * y - radius * radius) / (2 * radius);
      o.barriers.push_back({fmt::format("disc{}{}", d + 1, robots > 1 ? fmt::format("-{}", k + 1) : ""), beta});
    }
  }
  const ex p = obstacle_rational(spec.sharpness);
  for (std::size_t q = 0; q < spec.polygons.size(); ++q) {
    const auto& v = spec.polygons[q].vertices;
    const std::size_t m = v.size();
    double area = 0;
    for (std::size_t i = 0; i < m; ++i) area += v[i][0] * v[(i + 1) % m][1] - v[(i + 1) % m][0] * v[i][1];
    const double orientation = area > 0 ? 1 : -1;
    for (int k = 0; k < robots; ++k) {
      const ex x = model_.s[o.position[k][0]].symbol, y = model_.s[o.position[k][1]].symbol;
      ex exps = 0;
      for (std::size_t i = 0; i < m; ++i) {
        const auto& a = v[i];
        const auto& b = v[(i + 1) % m];
        const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
        const double nx = orientation * (b[1] - a[1]) / length, ny = -orientation * (b[0] - a[0]) / length;
        // h_i: the signed distance to edge i's line, outward, less the robot's radius.
        const ex h = obstacle_rational(nx) * (x - obstacle_rational(a[0])) +
                     obstacle_rational(ny) * (y - obstacle_rational(a[1])) - r_body;
        exps += GiNaC::exp(p * h);
      }
      // Smooth max less its overshoot: log(Σ e^{p h_i})/p − log(m)/p ≤ max_i h_i ≤ the distance − ρ.
      const ex beta = (GiNaC::log(exps) - GiNaC::log(GiNaC::numeric(static_cast<long>(m)))) / p;
      o.barriers.push_back({fmt::format("polygon{}{}", q + 1, robots > 1 ? fmt::format("-{}", k + 1) : ""), beta});
    }
  }
  if (o.separation > 0) {
    const ex sep = obstacle_rational(o.separation);
    for (int a = 0; a < robots; ++a)
      for (int b = a + 1; b < robots; ++b) {
        const ex dx = model_.s[o.position[a][0]].symbol - model_.s[o.position[b][0]].symbol;
        const ex dy = model_.s[o.position[a][1]].symbol - model_.s[o.position[b][1]].symbol;
        o.barriers.push_back({fmt::format("robots{}-{}", a + 1, b + 1), (dx * dx + dy * dy - sep * sep) / (2 * sep)});
      }
  }
  if (has_obstacles) {
    GiNaC::exmap at = values;
    for (unsigned i = 0; i < model_.ns(); ++i) at[model_.s[i].symbol] = obstacle_rational(at_goal[i]);
    for (const auto& b : o.barriers)
      if (!(obstacle_value(b.beta, at) > 0)) {
        error(spec.where, fmt::format("the goal is within the smoothing margin of barrier {} (log(m)/p of a polygon; "
                                      "raise control.obstacles.sharpness)",
                                      b.name));
        return;
      }
  }
  for (const auto& b : o.barriers) sum += 1 / b.beta;
  o.phi0 = goal.phi_s;
  o.gain = gain;
  goal.phi_s = o.phi0 * (1 + gain * sum);
  goal.phi_s_origin += goal.phi_s_origin.empty() ? "" : ", ";
  goal.phi_s_origin += fmt::format("times the obstacle barrier factor 1 + k_o Σ 1/β ({} barriers)", o.barriers.size());
  goal.obstacles = std::move(o);
}

void Builder::check_obstacles_at_start() {
  if (!model_.control.obstacles) return;
  const ObstacleSetup& o = *model_.control.obstacles;
  const GiNaC::exmap values = model_.parameter_values();
  std::vector<double> q0(model_.ns(), 0);
  for (unsigned i = 0; i < model_.ns(); ++i) q0[i] = obstacle_value(model_.simulation.q0[i], values);
  // Without a simulation block q0 is the default zero start, which has no line of its own: the
  // error then points at the obstacle (or the separation) that the start violates.
  SourceLocation start = spec_.simulation.where;
  if (const auto it = spec_.simulation.q0.find(o.spec.position[0]); it != spec_.simulation.q0.end())
    start = it->second.where;
  const bool start_located = start.line > 0;
  const auto where = [&](const SourceLocation& fallback) { return start_located ? start : fallback; };
  const std::string q0_name = start_located ? "simulation.q0" : "simulation.q0 (absent: the zero start)";
  const std::vector<double> c = clearances(o, q0.data());
  const std::vector<std::string> names = clearance_names(o);
  // A polygon's smooth distance is below the true one by up to log(m)/p: its barrier must be
  // positive at the start too, or ϕs there is on the wrong side of its pole.
  GiNaC::exmap at_start = values;
  for (unsigned i = 0; i < model_.ns(); ++i) at_start[model_.s[i].symbol] = obstacle_rational(q0[i]);
  bool clear = true;
  for (const double v : c) clear &= v > 0;
  for (const auto& b : o.barriers)
    if (clear && !(obstacle_value(b.beta, at_start) > 0)) {
      error(where(o.spec.where), fmt::format("{}: the start is within the smoothing margin of barrier {} (log(m)/p of "
                                             "a polygon; raise control.obstacles.sharpness or move the start)",
                                             q0_name, b.name));
      break;
    }
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c[k] > 0) continue;
    if (names[k] == "robots")
      error(where(o.spec.separation_where.line > 0 ? o.spec.separation_where : o.spec.where),
            fmt::format("{}: two robots start {:.4g} m apart, within the separation {:.4g} m", q0_name,
                        o.separation + c[k], o.separation));
    else
      error(where(obstacle_where(o, k)),
            fmt::format("{}: a robot starts in {} of control.obstacles (clearance {:.4g} m)", q0_name,
                        k < o.spec.discs.size() ? fmt::format("disc {}", k + 1)
                                                : fmt::format("polygon {}", k - o.spec.discs.size() + 1),
                        c[k]));
  }
}

}  // namespace model_building
}  // namespace pcdgen
