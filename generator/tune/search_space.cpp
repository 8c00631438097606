#include "tune/search_space.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "spec/diagnostic.hpp"

namespace pcdgen {

namespace {

bool uses(const std::vector<GiNaC::ex>& expressions, const GiNaC::symbol& k) {
  return std::any_of(expressions.begin(), expressions.end(), [&](const GiNaC::ex& e) { return e.has(k); });
}

// Whether the controller's closed loop depends on scalar gain k: through ϕs, PBVC's profile, or
// PBSC's switching set (q0 and bounds may also name gains; they are not tuned).
bool controller_uses(const Model& model, const std::string& controller, const GiNaC::symbol& k) {
  const ControlGoal& c = model.control;
  if (c.phi_s.has(k)) return true;
  if (controller == "pbvc") return uses(c.pbvc_profile, k) || uses(c.pbvc.target, k);
  for (const auto& point : c.pbsc_switching)
    if (uses(point, k)) return true;
  return uses(c.pbsc.target, k);
}

// ϕs(c·k) − c·ϕs(k) ≡ 0: then {ϕs(c·k) ≤ c·ε} = {ϕs(k) ≤ ε}, the stop rule's certified set.
bool homogeneous_of_degree_one(const GiNaC::ex& phi, const GiNaC::symbol& k) {
  const GiNaC::symbol c("tune_scale");
  return GiNaC::expand(phi.subs(k == c * k) - c * phi).is_zero();
}

void check_box(const std::string& name, double lower, double upper) {
  if (!std::isfinite(lower) || !std::isfinite(upper))
    throw TuneSettingsError(fmt::format("the search box of {} is not finite ([{}, {}])", name, lower, upper));
  if (!(lower < upper))
    throw TuneSettingsError(fmt::format("the search box of {} is empty ([{:g}, {:g}])", name, lower, upper));
}

}  // namespace

double spec_gain(const Model& model, const std::string& controller, const std::string& name) {
  const auto& overrides = controller == "pbvc" ? model.control.pbvc.gains : model.control.pbsc.gains;
  for (const auto& [n, v] : overrides)
    if (n == name) return v;
  for (const ParameterSymbol& g : model.control.gains)
    if (g.name.name == name) return g.value;
  return 0;
}

SearchSpace search_space(const Model& model, const ControllerPlan& plan, const SearchOptions& options) {
  if (!(options.factor > 1) || !std::isfinite(options.factor))
    throw TuneSettingsError(fmt::format("--factor must be a finite number > 1, got {}", options.factor));
  const std::vector<std::string>& controllers = options.controllers;
  const bool joint = controllers.size() > 1;
  auto overridden = [&](const std::string& controller, const std::string& name) {
    const auto& overrides = controller == "pbvc" ? model.control.pbvc.gains : model.control.pbsc.gains;
    return std::any_of(overrides.begin(), overrides.end(), [&](const auto& o) { return o.first == name; });
  };
  // The candidates, in a fixed order: scalar gains in spec order (shared, then each controller's
  // own), then bs, kp, kd, then δm.
  std::vector<TuneCoordinate> all;
  std::map<std::string, SourceLocation> where;
  std::map<std::string, bool> homogeneous;
  for (const ParameterSymbol& g : model.control.gains) {
    std::vector<std::string> users;
    for (const std::string& controller : controllers)
      if (controller_uses(model, controller, g.name.symbol)) users.push_back(controller);
    if (users.empty()) continue;
    const bool shared =
        joint && users.size() == controllers.size() &&
        std::none_of(users.begin(), users.end(), [&](const std::string& u) { return overridden(u, g.name.name); });
    for (const std::string& user : shared ? std::vector<std::string>{users.front()} : users) {
      TuneCoordinate c;
      c.gain = g.name.name;
      c.owner = shared ? "" : user;
      c.name = joint && !shared ? user + "." + c.gain : c.gain;
      c.kind = CoordinateKind::scalar_gain;
      c.spec = spec_gain(model, user, c.gain);
      c.scales_potential = model.control.phi_s.has(g.name.symbol);
      homogeneous[c.name] = c.scales_potential && homogeneous_of_degree_one(model.control.phi_s, g.name.symbol);
      where[c.name] = g.name.where;
      all.push_back(c);
    }
  }
  // bs, kp, kd: in a single controller's search its own (written to control.<controller>.gains,
  // so the other controller's gains stay as they are); in a joint one shared, unless the spec
  // already gives a controller its own, then one multiplier per controller.
  auto own = [&](const std::string& controller, const std::string& name) -> const std::vector<double>& {
    const DiagonalGains& g = controller == "pbvc" ? plan.terms().pbvc_gains : plan.terms().pbsc_gains;
    return name == "bs" ? g.bs : name == "kp" ? g.kp : g.kd;
  };
  auto own_diagonal = [&](const std::string& controller, const std::string& name) {
    return (controller == "pbvc" ? model.control.pbvc.diagonal : model.control.pbsc.diagonal).count(name) > 0;
  };
  for (const std::string name : {"bs", "kp", "kd"}) {
    const bool shared = joint && std::none_of(controllers.begin(), controllers.end(),
                                              [&](const std::string& u) { return own_diagonal(u, name); });
    for (const std::string& user : shared ? std::vector<std::string>{""} : controllers) {
      const std::vector<double>& entries = user.empty() ? (name == "bs"   ? plan.terms().bs
                                                           : name == "kp" ? plan.terms().kp
                                                                          : plan.terms().kd)
                                                        : own(user, name);
      if (entries.empty() || std::none_of(entries.begin(), entries.end(), [](double v) { return v > 0; })) continue;
      TuneCoordinate c;
      c.gain = name;
      c.owner = user;
      c.name = joint && !shared ? user + "." + name : name;
      c.kind = CoordinateKind::diagonal_gain;
      c.spec = 1;
      c.entries = entries;
      all.push_back(c);
    }
  }
  const ThresholdDerivation& thresholds = plan.thresholds();
  const bool pbsc = std::find(controllers.begin(), controllers.end(), "pbsc") != controllers.end();
  if (pbsc && thresholds.available && !plan.terms().pbsc_thresholds.has("delta_m")) {
    TuneCoordinate c;
    c.gain = "delta_m";
    c.owner = "pbsc";
    c.name = joint ? "pbsc.delta_m" : "delta_m";
    c.kind = CoordinateKind::delta_m;
    c.spec = thresholds.value.delta_m / thresholds.value.manifold_separation;
    c.lower = 0.05, c.upper = 0.45;  // strips of half-width < D/2 stay apart (28)
    all.push_back(c);
  }
  if (!joint)
    for (TuneCoordinate& c : all) c.owner = controllers.front();

  std::vector<std::string> chosen = options.free;
  if (chosen.empty())
    for (const TuneCoordinate& c : all) chosen.push_back(c.name);
  for (const auto& [name, range] : options.ranges)
    if (std::find(chosen.begin(), chosen.end(), name) == chosen.end())
      throw TuneSettingsError(fmt::format("--range {0}: {0} is not among the tuned gains", escape_control(name)));
  SearchSpace space;
  for (const std::string& name : chosen) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const TuneCoordinate& c) { return c.name == name; });
    if (it == all.end()) {
      std::string names;
      for (const TuneCoordinate& c : all) names += (names.empty() ? "" : ", ") + c.name;
      std::string who;
      for (const std::string& controller : controllers)
        who += (who.empty() ? "" : " or the ") + std::string(controller == "pbvc" ? "PBVC" : "PBSC");
      throw TuneSettingsError(fmt::format("--free {}: not a gain the {} of {} uses (those are: {})",
                                          escape_control(name), who, model.system, names));
    }
    if (std::any_of(space.coordinates.begin(), space.coordinates.end(),
                    [&](const TuneCoordinate& c) { return c.name == name; }))
      throw TuneSettingsError(fmt::format("--free names {} twice", name));
    TuneCoordinate c = *it;
    if (c.kind == CoordinateKind::scalar_gain) {
      if (c.scales_potential && !homogeneous[name])
        throw SpecError(where[name],
                        fmt::format("tune: ϕs is not homogeneous of degree 1 in gain '{}', so the stop level that "
                                    "certifies the spec's final error cannot be carried to other values of it; "
                                    "leave it out of --free",
                                    name));
      if (!(c.spec != 0) && !options.ranges.count(name))
        throw TuneSettingsError(
            fmt::format("the search box of {} is empty: its spec value is 0 (give --range {}=LO:HI)", name, name));
      c.lower = c.spec > 0 ? c.spec / options.factor : c.spec * options.factor;
      c.upper = c.spec > 0 ? c.spec * options.factor : c.spec / options.factor;
      if (c.scales_potential && !(c.spec > 0))
        throw TuneSettingsError(fmt::format("gain {} of ϕs must be positive to be tuned", name));
    } else if (c.kind == CoordinateKind::diagonal_gain) {
      c.lower = 1 / options.factor, c.upper = options.factor;
    }
    if (const auto r = options.ranges.find(name); r != options.ranges.end()) {
      c.lower = r->second.first, c.upper = r->second.second;
      if (c.kind == CoordinateKind::delta_m && !(c.lower > 0 && c.upper < 0.5))
        throw TuneSettingsError(
            fmt::format("--range delta_m: δm / D must lie in (0, 0.5) so the strips stay apart, got [{:g}, {:g}]",
                        c.lower, c.upper));
      if (c.kind != CoordinateKind::delta_m && (c.scales_potential || c.kind == CoordinateKind::diagonal_gain) &&
          !(c.lower > 0))
        throw TuneSettingsError(
            fmt::format("--range {}: the gain must stay positive, got [{:g}, {:g}]", name, c.lower, c.upper));
    }
    check_box(name, c.lower, c.upper);
    c.logarithmic = c.lower > 0 && c.kind != CoordinateKind::delta_m;
    space.coordinates.push_back(c);
  }
  if (space.coordinates.empty()) throw TuneSettingsError("nothing to tune: the search space has no coordinate");
  return space;
}

std::vector<double> SearchSpace::values(const std::vector<double>& unit) const {
  std::vector<double> out(coordinates.size());
  for (std::size_t i = 0; i < coordinates.size(); ++i) {
    const TuneCoordinate& c = coordinates[i];
    const double u = std::clamp(unit[i], 0.0, 1.0);
    out[i] = c.logarithmic ? c.lower * std::pow(c.upper / c.lower, u) : c.lower + u * (c.upper - c.lower);
  }
  return out;
}

std::vector<double> SearchSpace::unit(const std::vector<double>& values) const {
  std::vector<double> out(coordinates.size());
  for (std::size_t i = 0; i < coordinates.size(); ++i) {
    const TuneCoordinate& c = coordinates[i];
    const double v = std::clamp(values[i], c.lower, c.upper);
    out[i] = c.logarithmic ? std::log(v / c.lower) / std::log(c.upper / c.lower) : (v - c.lower) / (c.upper - c.lower);
  }
  return out;
}

std::pair<SearchSpace, std::vector<double>> SearchSpace::for_controller(const std::string& controller,
                                                                        const std::vector<double>& all) const {
  std::pair<SearchSpace, std::vector<double>> out;
  for (std::size_t i = 0; i < coordinates.size(); ++i) {
    if (!coordinates[i].owner.empty() && coordinates[i].owner != controller) continue;
    TuneCoordinate c = coordinates[i];
    c.name = c.gain;
    out.first.coordinates.push_back(c);
    out.second.push_back(all[i]);
  }
  return out;
}

std::vector<double> SearchSpace::spec_values() const {
  std::vector<double> out;
  for (const TuneCoordinate& c : coordinates) out.push_back(c.spec);
  return out;
}

}  // namespace pcdgen
