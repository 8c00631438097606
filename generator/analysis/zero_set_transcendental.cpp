#include "analysis/zero_set_transcendental.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/transcendental_roots.hpp"
#include "analysis/zero_set_points.hpp"
#include "io/text.hpp"
#include "symbolic/canonical_order.hpp"
#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen::zero_set_detail {
namespace {

using GiNaC::ex;

bool is_circle_relation(const Prepared& p, const ex& g) {
  const auto relations = p.ring->circle_relations();
  return std::any_of(relations.begin(), relations.end(), [&](const ex& r) { return (g - r).expand().is_zero(); });
}

// The sine and cosine variables (indices into p.variables) of the coordinate of plain variable j.
std::pair<std::size_t, std::size_t> trig_of(const Prepared& p, std::size_t j) {
  std::size_t s = 0, c = 0;
  for (std::size_t i = 0; i < p.variables.size(); ++i)
    if (p.variables[i].angle == p.variables[j].angle) {
      if (p.variables[i].kind == RingVariable::Kind::sine) s = i;
      if (p.variables[i].kind == RingVariable::Kind::cosine) c = i;
    }
  return {s, c};
}

std::vector<std::string> equations_of(const Prepared& p, const std::vector<ex>& generators) {
  std::vector<std::string> out;
  for (const auto& g : generators)
    if (!is_circle_relation(p, g)) out.push_back(to_text(p.ring->to_spec(g)) + " = 0");
  return out;
}

std::string box_text(const std::string& name, const RootBox& b) {
  return fmt::format("{} in [{:.12g}, {:.12g}]", name, b.lo, b.hi);
}

// The equations other than S² + C² − 1, shortest first (ties by text, so the choice is the same
// in every run).
std::vector<ex> sorted_equations(const Prepared& p, const std::vector<ex>& generators) {
  std::vector<ex> out;
  for (const auto& g : generators)
    if (!is_circle_relation(p, g)) out.push_back(g);
  std::sort(out.begin(), out.end(), [](const ex& a, const ex& b) {
    const std::size_t x = expression_size(a), y = expression_size(b);
    return x != y ? x < y : canonical_text(a) < canonical_text(b);
  });
  return out;
}

// The relaxed dimensions of the coordinates other than θ's, all free in a `univariate` component.
int others_relaxed(const Prepared& p, std::size_t plain) {
  int out = 0;
  for (const auto& v : p.variables)
    if (v.angle != p.variables[plain].angle && v.kind != RingVariable::Kind::cosine) ++out;
  return out;
}

}  // namespace

ex solved_equation(const Prepared& p, const std::vector<ex>& generators) {
  const auto equations = sorted_equations(p, generators);
  return equations.empty() ? ex(0) : equations.front();
}

bool needs_branches(const Prepared& p, const std::vector<ex>& generators, int relaxed_dimension, std::size_t plain) {
  return p.variables[plain].bounded && sorted_equations(p, generators).size() > 1 &&
         relaxed_dimension != others_relaxed(p, plain);
}

int mixed_coordinates(const Prepared& p) {
  return static_cast<int>(std::count_if(p.variables.begin(), p.variables.end(), [](const RingVariable& v) {
    return v.kind == RingVariable::Kind::plain && v.mixed;
  }));
}

MixedCase mixed_case(const Prepared& p, const std::vector<ex>& generators, std::size_t& plain) {
  std::vector<std::size_t> involved;
  for (std::size_t j = 0; j < p.variables.size(); ++j)
    if (p.variables[j].kind == RingVariable::Kind::plain && p.variables[j].mixed &&
        std::any_of(generators.begin(), generators.end(), [&](const ex& g) { return g.has(p.variables[j].symbol); }))
      involved.push_back(j);
  if (involved.empty()) return MixedCase::algebraic;
  if (involved.size() > 1) return MixedCase::other;
  plain = involved[0];
  const auto [s, c] = trig_of(p, plain);
  for (const auto& g : generators) {
    if (is_circle_relation(p, g)) continue;  // another angle's S² + C² − 1 leaves it free
    for (std::size_t i = 0; i < p.variables.size(); ++i)
      if (i != plain && i != s && i != c && g.has(p.variables[i].symbol)) return MixedCase::other;
  }
  return MixedCase::univariate;
}

std::optional<ZeroSetComponent> univariate_component(const Prepared& p, const std::vector<ex>& generators,
                                                     int relaxed_dimension, std::size_t plain,
                                                     const std::vector<std::vector<ex>>* branches, std::string& note) {
  const RingVariable& theta = p.variables[plain];
  const auto [si, ci] = trig_of(p, plain);
  const GiNaC::symbol& x = theta.symbol;
  const GiNaC::symbol& S = p.variables[si].symbol;
  const GiNaC::symbol& C = p.variables[ci].symbol;
  // The shortest equation is solved; the others are checked on its roots' boxes.
  const std::vector<ex> equations = sorted_equations(p, generators);
  if (!theta.bounded || equations.empty()) return undecided_component(p, generators, relaxed_dimension);
  // Slightly beyond the bounds, so that a root on a bound is isolated rather than cut in two.
  const double margin = 1e-6 * std::max(1.0, std::max(std::abs(theta.lower), std::abs(theta.upper)));
  const TranscendentalRoots found = isolate_roots(equations[0], x, S, C, theta.lower - margin, theta.upper + margin);
  bool zero_solves_all = true;
  for (const auto& g : equations) zero_solves_all &= g.subs(GiNaC::lst{x, S, C}, GiNaC::lst{0, 0, 1}).is_zero();
  auto excluded_by_others = [&](const RootBox& b) {
    for (std::size_t i = 1; i < equations.size(); ++i)
      if (no_zero_in(equations[i], x, S, C, b.lo, b.hi)) return true;
    return false;
  };

  ZeroSetComponent c;
  c.equations = equations_of(p, generators);
  for (const auto& g : generators) c.ideal.push_back(p.ring->to_spec(g));
  // θ is fixed at each root; every other coordinate of the ring is free in the component (once
  // per coordinate here, twice in the relaxation for another θ that is x and (S, C)).
  for (const auto& v : p.variables)
    if (v.angle != theta.angle &&
        (v.kind == RingVariable::Kind::sine || (v.kind == RingVariable::Kind::plain && !v.mixed)))
      ++c.dimension;
  if (relaxed_dimension == others_relaxed(p, plain)) {
    // Finitely many (θ, S, C), all algebraic: S = sin θ, C = cos θ with θ algebraic and nonzero
    // would make e^(iθ) = C + iS algebraic, which Lindemann–Weierstrass excludes. So θ = 0 is the
    // only candidate, decided exactly.
    if (!zero_solves_all) {
      note += fmt::format(
          "{}a component whose points are algebraic with {} ≠ 0 has none with S = sin {} "
          "(Lindemann–Weierstrass), so it was left out",
          note.empty() ? "" : "; ", theta.name, theta.name);
      return std::nullopt;
    }
    c.in_bounds = theta.lower <= 0 && theta.upper >= 0 ? "yes" : "no";
    if (c.dimension == 0)
      c.real_points.push_back(fmt::format("{} = 0", theta.name) +
                              (c.in_bounds == "yes" ? "" : " (outside the bounds)"));
    Point z = starts(p, 1).front();
    z[plain] = 0, z[si] = 0, z[ci] = 1;
    c.check = fmt::format(
        "{} = 0 exactly, the only point (its others are algebraic with {} ≠ 0: none by "
        "Lindemann–Weierstrass); {}",
        theta.name, theta.name, confirm(p, generators, z, c.confirmed));
    return c;
  }
  // On a curve of the relaxation (several equations), a unique root of the first equation in a box
  // is a point of the curve when every other component of V(first equation, S² + C² − 1) is
  // excluded on that box: the point lies on one of them.
  auto on_this_curve = [&](const RootBox& b) {
    if (!branches) return false;
    try {
      for (const auto& branch : *branches)
        if (std::none_of(branch.begin(), branch.end(), [&](const ex& g) { return no_zero_in(g, x, S, C, b.lo, b.hi); }))
          return false;
    } catch (const std::invalid_argument&) {
      return false;  // a generator outside θ, sin θ, cos θ: not decided
    }
    return true;
  };
  std::vector<double> inside, outside;
  std::vector<std::string> proofs;
  for (const auto& r : found.roots) {
    if (excluded_by_others(r)) continue;
    const bool is_zero = r.lo <= 0 && r.hi >= 0 && found.zero_is_root;
    if (equations.size() > 1 && !(is_zero && zero_solves_all) && !on_this_curve(r)) {  // maybe of the first only
      c.undecided.push_back(box_text(theta.name, r) + " (a root of " + to_text(p.ring->to_spec(equations[0])) +
                            " = 0; the other equations were not proved to vanish there)");
      continue;
    }
    const double value = is_zero ? 0.0 : 0.5 * (r.lo + r.hi);
    if (is_zero || (r.lo >= theta.lower && r.hi <= theta.upper)) {
      if (value >= theta.lower && value <= theta.upper) {
        inside.push_back(value);
        proofs.push_back(is_zero ? fmt::format("{} = 0 exactly", theta.name)
                                 : box_text(theta.name, r) + " holds exactly one root (interval Newton" +
                                       (equations.size() > 1 ? ", the other components excluded there)" : ")"));
      } else {
        outside.push_back(value);
      }
    } else if (r.hi < theta.lower || r.lo > theta.upper) {
      outside.push_back(value);
    } else {
      c.undecided.push_back(box_text(theta.name, r) + " (exactly one root, on a bound: inside or outside not decided)");
    }
  }
  for (const auto& b : found.undecided) {
    if (excluded_by_others(b)) continue;
    c.undecided.push_back(box_text(theta.name, b) + " (neither a single root nor none could be proved)");
    // θ = 0 solves every equation exactly: a real point, although other roots may lie beside it.
    if (b.lo <= 0 && b.hi >= 0 && zero_solves_all && theta.lower <= 0 && theta.upper >= 0) {
      inside.push_back(0.0);
      proofs.push_back(fmt::format("{} = 0 exactly", theta.name));
    }
  }
  if (inside.empty() && outside.empty() && c.undecided.empty()) {
    c.in_bounds = "no";
    c.check = fmt::format(
        "no real point: {} in [{}, {}] holds no {} (interval Newton on {} = 0 and interval bounds, outward rounding)",
        theta.name, number_text(theta.lower), number_text(theta.upper),
        equations.size() > 1 ? "common root of its equations" : "root", to_text(p.ring->to_spec(equations[0])));
    return c;
  }
  const std::string name = theta.name;
  auto point = [&](double v) { return fmt::format("{} = {}", name, number_text(v)); };
  if (c.dimension == 0) {
    for (double v : inside) c.real_points.push_back(point(v));
    for (double v : outside) c.real_points.push_back(point(v) + " (outside the bounds)");
  }
  c.in_bounds = !inside.empty() ? "yes" : (c.undecided.empty() ? "no" : "not decided");
  if (inside.empty()) {
    c.check = c.undecided.empty() ? "no root inside the bounds (interval Newton)"
                                  : "not confirmed: no root inside the bounds was certified";
    return c;
  }
  Point z = starts(p, 1).front();
  z[plain] = inside.front();
  z[si] = std::sin(inside.front());
  z[ci] = std::cos(inside.front());
  const std::string evidence = confirm(p, generators, z, c.confirmed);
  c.check = fmt::format("{}; {}", joined(proofs, "; "), evidence);
  if (c.dimension > 0) {  // the points are not listed as real points of a component of positive dimension
    std::vector<std::string> values;
    for (double t : inside) values.push_back(number_text(t));
    c.check = fmt::format("{} at {}: {}", name, joined(values, ", "), c.check);
  }
  return c;
}

ZeroSetComponent undecided_component(const Prepared& p, const std::vector<ex>& generators, int relaxed_dimension) {
  ZeroSetComponent c;
  c.equations = equations_of(p, generators);
  for (const auto& g : generators) c.ideal.push_back(p.ring->to_spec(g));
  c.dimension = std::max(0, relaxed_dimension - mixed_coordinates(p));
  c.in_bounds = "not decided";
  c.undecided.push_back(
      "its real points were not isolated (a coordinate inside and outside sin/cos together with "
      "other coordinates, or unbounded)");
  c.check = "not decided";
  return c;
}

}  // namespace pcdgen::zero_set_detail
