#include "analysis/zero_set.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "analysis/singular_script.hpp"
#include "analysis/zero_set_points.hpp"
#include "analysis/zero_set_problem.hpp"
#include "analysis/zero_set_transcendental.hpp"
#include "io/budget.hpp"
#include "io/subprocess.hpp"
#include "io/text.hpp"
#include "symbolic/real_algebra.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using namespace zero_set_detail;

ex parse(const std::string& text, const GiNaC::symtab& table) {
  GiNaC::parser reader(table, true);
  return reader(text);
}

// Everything about one component, from Singular's raw lines: exact exclusion of complex-only
// components, real points, the equations in the spec's names, and the numeric check.
// `real_radical`: set when the component's real dimension may be below its complex one (no real
// point found, or only singular ones); the caller then decomposes its real radical instead.
std::optional<ZeroSetComponent> finish_component(const Prepared& p, const RawComponent& raw, std::string& note,
                                                 bool* real_radical = nullptr) {
  const GiNaC::symtab table = p.ring->symbol_table();
  std::vector<ex> generators;
  for (const auto& g : raw.generators) generators.push_back(parse(g, table));
  const std::size_t n = p.variables.size();
  std::vector<std::optional<GiNaC::numeric>> value(n);
  for (const auto& [t, text] : raw.values) {
    const ex v = parse(text, table);
    if (GiNaC::is_a<GiNaC::numeric>(v)) value[t] = GiNaC::ex_to<GiNaC::numeric>(v);
  }
  ZeroSetComponent c;
  c.dimension = raw.dimension;
  const auto relations = p.ring->circle_relations();
  auto is_relation = [&](const ex& g) {
    return std::any_of(relations.begin(), relations.end(), [&](const ex& r) { return (g - r).expand().is_zero(); });
  };

  // Real points: sound exclusion first, then numeric location.
  std::map<ex, Interval, GiNaC::ex_is_less> everywhere, bounds;
  for (const auto& v : p.variables) {
    const double inf = std::numeric_limits<double>::infinity();
    const Interval all = v.kind == RingVariable::Kind::plain ? Interval{-inf, inf} : Interval{-1, 1};
    everywhere[v.symbol] = all;
    bounds[v.symbol] = v.kind == RingVariable::Kind::plain && v.bounded ? Interval{v.lower, v.upper} : all;
  }
  std::vector<Point> points;
  bool no_real_point = false, none_in_bounds = false;
  for (const auto& g : generators) {
    no_real_point |= !interval_of(g, everywhere).contains_zero();
    none_in_bounds |= !interval_of(g, bounds).contains_zero();
  }
  std::vector<ex> system = generators;
  if (raw.dimension == 0 && !no_real_point) {
    std::vector<std::vector<double>> roots(n);
    for (const auto& [t, text] : raw.eliminants) {
      const ex e = parse(text, table);
      if (real_root_count(e, p.variables[t].symbol) == 0) no_real_point = true;  // Sturm: exact
      roots[t] = real_roots(e, p.variables[t].symbol);
    }
    if (!no_real_point) {
      std::vector<Point> candidates{Point(n)};
      for (std::size_t t = 0; t < n; ++t) {
        std::vector<Point> next;
        for (const auto& z : candidates)
          for (double r : roots[t]) {
            Point w = z;
            w[t] = r;
            next.push_back(w);
          }
        candidates = std::move(next);
        if (candidates.size() > 4096) break;
      }
      for (const auto& z : candidates) {
        double residual = 0;
        for (const auto& g : generators) residual = std::max(residual, std::abs(evaluate_at(g, p, z)));
        if (residual < 1e-8)
          if (auto polished = newton_onto(p, system, z)) points.push_back(*polished);
      }
    }
  }
  if (no_real_point) {
    note += fmt::format("{}a component of dimension {} without real points was left out", note.empty() ? "" : "; ",
                        raw.dimension);
    return std::nullopt;
  }
  if (raw.dimension > 0) {
    for (const auto& z0 : starts(p, 24))
      if (auto z = newton_onto(p, system, z0)) {
        align_mixed(p, *z);  // θ is free in the component where it is mixed (the other cases come not here)
        points.push_back(*z);
        if (inside_bounds(p, *z)) break;
      }
    if (real_radical)
      *real_radical = std::none_of(points.begin(), points.end(),
                                   [&](const Point& z) { return smooth_point(p, generators, z, raw.dimension); });
  }

  // Equations in the spec's names: fixed coordinates as values, the rest as generators.
  std::vector<bool> fixed(n, false);
  for (std::size_t j = 0; j < n; ++j) {
    const auto& v = p.variables[j];
    if (v.kind == RingVariable::Kind::plain && value[j]) {
      c.equations.push_back(fmt::format("{} = {}", v.name, to_text(*value[j])));
      fixed[j] = true;
    } else if (v.kind == RingVariable::Kind::sine && value[j]) {
      for (std::size_t i = 0; i < n; ++i)
        if (p.variables[i].kind == RingVariable::Kind::cosine && p.variables[i].angle == v.angle && value[i]) {
          const double theta = std::atan2(value[j]->to_double(), value[i]->to_double());
          c.equations.push_back(fmt::format("{} = {}", v.name, number_text(theta)));
          fixed[j] = fixed[i] = true;
        }
    }
  }
  for (const auto& g : generators) {
    c.ideal.push_back(p.ring->to_spec(g));
    bool only_fixed = true;
    for (std::size_t j = 0; j < n; ++j) only_fixed &= fixed[j] || !g.has(p.variables[j].symbol);
    if (only_fixed || is_relation(g)) continue;
    c.equations.push_back(to_text(p.ring->to_spec(g)) + " = 0");
  }
  if (raw.dimension == 0)
    for (const auto& z : points)
      c.real_points.push_back(point_text(p, z) + (inside_bounds(p, z) ? "" : " (outside the bounds)"));
  const bool some_inside =
      std::any_of(points.begin(), points.end(), [&](const Point& z) { return inside_bounds(p, z); });
  c.in_bounds =
      some_inside ? "yes" : (none_in_bounds || (raw.dimension == 0 && !points.empty()) ? "no" : "not decided");
  if (points.empty()) {
    c.check = "not confirmed: no real point on it was located numerically (its absence is not proved, so it is kept)";
  } else {
    const Point& z =
        some_inside ? *std::find_if(points.begin(), points.end(), [&](const Point& q) { return inside_bounds(p, q); })
                    : points.front();
    c.check = confirm(p, generators, z, c.confirmed);
  }
  return c;
}

// A relaxed curve whose roots need the other components of V(its solved equation, S² + C² − 1).
struct Curve {
  std::size_t problem, position;  // component at `position` of that problem's result
  RawComponent raw;
  ex solved, circle;  // the equation solved in θ, and θ's S² + C² − 1
};

// Generators equal one for one up to rational factors: the same ideal (the converse is not needed:
// a prime not recognised as the component itself only leaves its roots undecided).
bool same_generators(const std::vector<ex>& a, const std::vector<ex>& b) {
  if (a.size() != b.size()) return false;
  return std::all_of(a.begin(), a.end(), [&](const ex& g) {
    return std::any_of(b.begin(), b.end(), [&](const ex& h) {
      if (h.is_zero()) return g.is_zero();
      return GiNaC::is_a<GiNaC::numeric>(GiNaC::normal(g / h));
    });
  });
}

// A component of a ring with a coordinate both inside and outside sin/cos (the relaxation of
// analysis/zero_set_transcendental.hpp), in the spec's terms.
// `branches`: see univariate_component; without them, `needs` is set when they would decide more.
std::optional<ZeroSetComponent> finish_relaxed(const Prepared& p, const RawComponent& raw, std::string& note,
                                               const std::vector<std::vector<ex>>* branches = nullptr,
                                               bool* needs = nullptr) {
  const GiNaC::symtab table = p.ring->symbol_table();
  std::vector<ex> generators;
  for (const auto& g : raw.generators) generators.push_back(parse(g, table));
  std::size_t plain = 0;
  switch (mixed_case(p, generators, plain)) {
    case MixedCase::algebraic: {
      // θ is free in the relaxed component: the true one is given by S, C alone, one dimension less.
      auto c = finish_component(p, raw, note);
      if (!c) return c;
      c->dimension = std::max(0, c->dimension - mixed_coordinates(p));
      // A point in the spec's terms (every equation "name = value"): its one real point.
      const bool point = c->dimension == 0 && c->real_points.empty() && !c->equations.empty() &&
                         std::all_of(c->equations.begin(), c->equations.end(), [&](const std::string& e) {
                           const std::string name = e.substr(0, e.find(" = "));
                           return std::any_of(p.variables.begin(), p.variables.end(),
                                              [&](const RingVariable& v) { return v.name == name; });
                         });
      if (point)
        c->real_points.push_back(joined(c->equations, ", ") + (c->in_bounds == "no" ? " (outside the bounds)" : ""));
      return c;
    }
    case MixedCase::univariate:
      if (needs) *needs = !branches && needs_branches(p, generators, raw.dimension, plain);
      return univariate_component(p, generators, raw.dimension, plain, branches, note);
    case MixedCase::other:
      break;
  }
  return undecided_component(p, generators, raw.dimension);
}

}  // namespace

// Singular seeds its random generator from the clock, and minAssGTZ's random changes of
// coordinates then pick different (equivalent) components and bases from one second to the next,
// so that two runs of the same spec could print different reports. A fixed seed makes every run
// take the same path (determinism_test caught this at a second boundary).
const std::vector<std::string> singular_command{"Singular", "-q", "--no-rc", "--no-warn", "-t", "--random=20170101"};

// The relaxed curves' roots of their solved equation are points of the curve where every other
// minimal prime of (solved equation, S² + C² − 1) is excluded (one more Singular run for all).
static void certify_on_curves(std::vector<Prepared>& prepared, const std::vector<Curve>& curves,
                              const ZeroSetOptions& options) {
  std::string script = "option(redSB);\nLIB \"primdec.lib\";\nLIB \"elim.lib\";\n";
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const Prepared& p = prepared[curves[k].problem];
    script += primes_script(p, 200000 + static_cast<int>(k), {curves[k].solved, curves[k].circle});
  }
  const SubprocessResult run = run_subprocess(singular_command, script + "quit;\n", {options.seconds, 4096});
  const std::map<int, RawResult> primes = parse_output(run.output);
  // From the back, so that earlier positions stay valid when a component is dropped.
  for (std::size_t k = curves.size(); k-- > 0;) {
    Prepared& p = prepared[curves[k].problem];
    const auto it = primes.find(200000 + static_cast<int>(k));
    if (it == primes.end() || !it->second.done) continue;  // the component keeps its undecided roots
    const GiNaC::symtab table = p.ring->symbol_table();
    std::vector<ex> own;
    for (const auto& g : curves[k].raw.generators) own.push_back(parse(g, table));
    std::vector<std::vector<ex>> branches;
    bool found_itself = false;
    for (const auto& component : it->second.components) {
      std::vector<ex> generators;
      for (const auto& g : component.generators) generators.push_back(parse(g, table));
      if (!found_itself && same_generators(generators, own))
        found_itself = true;
      else
        branches.push_back(generators);
    }
    if (!found_itself) continue;
    std::string note;
    auto c = finish_relaxed(p, curves[k].raw, note, &branches);
    auto& components = p.result.components;
    if (c)
      components[curves[k].position] = *c;
    else
      components.erase(components.begin() + static_cast<long>(curves[k].position));
    if (!note.empty()) p.result.reason += (p.result.reason.empty() ? "" : "; ") + note;
  }
}

bool rank_never_drops(const Model& model, const RankDropProblem& problem) {
  Prepared p;
  prepare(model, problem, p);
  return p.result.status == ZeroSetStatus::computed && !p.result.reason.empty();
}

const char* status_text(ZeroSetStatus s) {
  switch (s) {
    case ZeroSetStatus::computed:
      return "computed";
    case ZeroSetStatus::not_computed:
      return "not computed";
    case ZeroSetStatus::not_applicable:
      return "not applicable";
  }
  return "";
}

std::vector<ZeroSet> rank_drop_sets(const Model& model, const std::vector<RankDropProblem>& problems,
                                    const ZeroSetOptions& options) {
  const budget::Phase phase("singular sets");  // named if the time budget runs out here
  std::vector<Prepared> prepared(problems.size());
  std::string script = "option(redSB);\nLIB \"primdec.lib\";\nLIB \"elim.lib\";\n";
  std::map<std::string, int> seen;  // identical problems (stacked agents) are computed once
  int count = 0;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    Prepared& p = prepared[i];
    prepare(model, problems[i], p);
    if (p.result.status != ZeroSetStatus::computed || !p.result.reason.empty()) continue;
    if (binomial(static_cast<unsigned>(p.columns.size()), p.dimension) > options.max_minors) {
      p.result.status = ZeroSetStatus::not_computed;
      p.result.reason = fmt::format("more than {} maximal minors", options.max_minors);
      continue;
    }
    const std::string body = script_for(p, 0);
    if (const auto it = seen.find(body); it != seen.end()) {
      p.batch_index = it->second;
      continue;
    }
    p.batch_index = count++;
    seen[body] = p.batch_index;
    script += script_for(p, p.batch_index);
  }
  script += "quit;\n";

  std::map<int, RawResult> raw;
  std::string failure;
  if (count > 0) {
    const SubprocessResult run = run_subprocess(singular_command, script, {options.seconds, 4096});
    if (!run.started)
      failure = "Singular could not be run (" + run.error + "; scripts/install-deps.sh installs it)";
    else if (run.timed_out)
      failure = fmt::format("Singular did not finish within {:.0f} s", options.seconds);
    else if (run.exit_code != 0)
      failure = "Singular failed (" + (run.error.empty() ? "exit " + std::to_string(run.exit_code) : run.error) + ")";
    raw = parse_output(run.output);
  }
  struct Doubtful {
    std::size_t problem, position;  // component at `position` of prepared[problem].result
    int batch;                      // index of its real-radical computation
  };
  std::vector<Doubtful> doubtful;
  std::vector<Curve> curves;
  std::map<std::string, int> radical_seen;
  std::string radical_script = "option(redSB);\nLIB \"primdec.lib\";\nLIB \"realrad.lib\";\n";
  for (std::size_t i = 0; i < prepared.size(); ++i) {
    Prepared& p = prepared[i];
    if (p.batch_index < 0) continue;
    const auto it = raw.find(p.batch_index);
    if (it == raw.end() || !it->second.done) {
      p.result.status = ZeroSetStatus::not_computed;
      p.result.reason = failure.empty() ? "Singular's output for this set is incomplete" : failure;
      continue;
    }
    std::string note;
    for (const auto& component : it->second.components) {
      bool real_radical = false;
      std::optional<ZeroSetComponent> c;
      if (p.ring->has_mixed()) {
        bool needs = false;
        c = finish_relaxed(p, component, note, nullptr, &needs);
        if (!c) continue;
        if (needs) {
          const auto& table = p.ring->symbol_table();
          std::vector<ex> generators;
          for (const auto& g : component.generators) generators.push_back(parse(g, table));
          std::size_t plain = 0;
          mixed_case(p, generators, plain);
          ex circle = 0;  // θ's S² + C² − 1
          for (const auto& r : p.ring->circle_relations())
            for (const auto& v : p.variables)
              if (v.kind == RingVariable::Kind::sine && v.angle == p.variables[plain].angle && r.has(v.symbol))
                circle = r;
          curves.push_back({i, p.result.components.size(), component, solved_equation(p, generators), circle});
        }
        p.result.components.push_back(*c);
        continue;
      }
      c = finish_component(p, component, note, &real_radical);
      if (!c) continue;
      if (real_radical) {
        const std::string body = real_radical_script(p, 0, component.generators);
        auto [at, fresh] = radical_seen.try_emplace(body, static_cast<int>(radical_seen.size()));
        if (fresh) radical_script += real_radical_script(p, 100000 + at->second, component.generators);
        doubtful.push_back({i, p.result.components.size(), at->second});
      }
      p.result.components.push_back(*c);
    }
    p.result.reason = note;
  }
  if (!doubtful.empty()) {
    const SubprocessResult run = run_subprocess(singular_command, radical_script + "quit;\n", {options.seconds, 4096});
    const std::map<int, RawResult> radical = parse_output(run.output);
    // Replace from the back, so that earlier positions stay valid.
    for (auto d = doubtful.rbegin(); d != doubtful.rend(); ++d) {
      Prepared& p = prepared[d->problem];
      auto& components = p.result.components;
      const auto it = radical.find(100000 + d->batch);
      if (it == radical.end() || !it->second.done) {
        components[d->position].check += "; its real dimension may be lower (the real radical did not finish)";
        continue;
      }
      std::vector<ZeroSetComponent> real;
      std::string note;
      for (const auto& component : it->second.components)
        if (auto c = finish_component(p, component, note)) real.push_back(*c);
      if (real.empty()) note = "a component without real points (its real radical is 1) was left out";
      if (!note.empty()) p.result.reason += (p.result.reason.empty() ? "" : "; ") + note;
      components.erase(components.begin() + static_cast<long>(d->position));
      components.insert(components.begin() + static_cast<long>(d->position), real.begin(), real.end());
    }
  }
  if (!curves.empty()) certify_on_curves(prepared, curves, options);
  std::vector<ZeroSet> out;
  for (auto& p : prepared) out.push_back(std::move(p.result));
  return out;
}

}  // namespace pcdgen
