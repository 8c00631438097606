// Trigonometric identities and transcendental singular sets on invented systems (tests/analysis/specs/trig): structure
// checks and printed entries modulo sin² + cos² = 1 and the angle-addition identities, relative angles in the singular
// sets, and singular sets of entries with a coordinate inside and outside sin/cos.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "analysis/controllability.hpp"
#include "analysis/front_half.hpp"
#include "io/text.hpp"
#include "spec/diagnostic.hpp"
#include "symbolic/canonical_order.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace trig_identities_test {

const std::string trig_corpus = std::string(PCDGEN_SOURCE_DIR) + "/tests/analysis/specs/trig/";

FrontHalf analysed(const std::string& file) { return front_half(trig_corpus + file, FrontHalfOptions::analysis()); }

// Entry by entry equal as functions (exact zero test of the difference); the symbols of the two
// models are matched by name.
void expect_equal_matrices(const GiNaC::matrix& x, const Model& mx, const GiNaC::matrix& y, const Model& my,
                           const std::string& what) {
  ASSERT_EQ(x.rows(), y.rows()) << what;
  ASSERT_EQ(x.cols(), y.cols()) << what;
  GiNaC::exmap rename;
  auto names = [](const Model& m) {
    std::vector<std::pair<std::string, GiNaC::ex>> out;
    for (const auto& q : m.s) out.emplace_back(q.name, q.symbol);
    for (const auto& q : m.r) out.emplace_back(q.name, q.symbol);
    for (const auto& p : m.parameters) out.emplace_back(p.name.name, p.name.symbol);
    return out;
  };
  for (const auto& [name, symbol] : names(my))
    for (const auto& [other, target] : names(mx))
      if (name == other) rename[symbol] = target;
  for (unsigned i = 0; i < x.rows(); ++i)
    for (unsigned j = 0; j < x.cols(); ++j)
      EXPECT_TRUE(is_zero_exactly(x(i, j) - y(i, j).subs(rename)))
          << what << "[" << i << "," << j << "]: " << canonical_text(x(i, j)) << " vs " << canonical_text(y(i, j));
}

// The sets as text: each one's status (with the reason when not computed) and its equations.
std::vector<std::string> equations(const std::vector<ZeroSet>& sets) {
  std::vector<std::string> out;
  for (const auto& z : sets) {
    out.push_back(std::string(status_text(z.status)) +
                  (z.status == ZeroSetStatus::not_computed ? ": " + z.reason : ""));
    for (const auto& c : z.components)
      for (const auto& e : c.equations) out.push_back(e);
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool has_symbol_named(const GiNaC::ex& e, const std::string& name) {
  if (GiNaC::is_a<GiNaC::symbol>(e)) return GiNaC::ex_to<GiNaC::symbol>(e).get_name() == name;
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (has_symbol_named(e.op(i), name)) return true;
  return false;
}

// dx − a(cos²θ + sin²θ)dθ with θ constrained was rejected as depending on θ; it is the spec with
// the identity simplified, entry for entry.
TEST(TrigIdentities, AnIdentityInAsIsAcceptedAndDecomposesAsTheSimplifiedSpec) {
  const FrontHalf with = analysed("identity_in_constraint.yaml");
  const FrontHalf plain = analysed("screw_plain.yaml");
  expect_equal_matrices(with.model.constraint_s, with.model, plain.model.constraint_s, plain.model, "As");
  expect_equal_matrices(with.model.M, with.model, plain.model.M, plain.model, "M");
  for (unsigned i = 0; i < with.model.constraint_s.rows(); ++i)
    for (unsigned j = 0; j < with.model.constraint_s.cols(); ++j)
      EXPECT_FALSE(has_symbol_named(with.model.constraint_s(i, j), "theta"))
          << canonical_text(with.model.constraint_s(i, j));
  expect_equal_matrices(with.decomposition.Ds, with.model, plain.decomposition.Ds, plain.model, "Ds");
  expect_equal_matrices(with.decomposition.Hs, with.model, plain.decomposition.Hs, plain.model, "Hs");
  expect_equal_matrices(with.decomposition.M2tDs, with.model, plain.decomposition.M2tDs, plain.model, "M2tDs");
  EXPECT_EQ(with.decomposition.beta_verdict, plain.decomposition.beta_verdict);
}

// A real dependence is still rejected: dx − a cos θ dθ with θ constrained.
TEST(TrigIdentities, ARealDependenceOnAConstrainedCoordinateIsStillRejected) {
  std::string text = *read_file(trig_corpus + "identity_in_constraint.yaml");
  const std::string from = "dx - a*(cos(theta)^2 + sin(theta)^2)*dtheta";
  text.replace(text.find(from), from.size(), "dx - a*(cos(theta)^2 + sin(2*theta))*dtheta");
  try {
    front_half_of_text(text, "dependent.yaml", FrontHalfOptions::analysis());
    FAIL() << "expected the constraint to be rejected";
  } catch (const SpecErrors& e) {
    EXPECT_NE(std::string(e.what()).find("depends on the constrained coordinate theta"), std::string::npos) << e.what();
  }
}

// (cos(ψ+θ) sin θ − cos θ sin(ψ+θ)) l ma is −l ma sin ψ: M, M2ᵀDs and det M print without θ.
TEST(TrigIdentities, AnEntryThatIsSimplerInDisguisePrintsSimplified) {
  const FrontHalf f = analysed("constant_in_disguise.yaml");
  const Model& m = f.model;
  GiNaC::symtab table;
  for (const auto& q : m.r) table[q.name] = q.symbol;
  for (const auto& p : m.parameters) table[p.name.name] = p.name.symbol;
  GiNaC::parser reader(table, true);
  EXPECT_EQ(canonical_text(m.M(0, 2)), canonical_text(reader("-l*ma*sin(psi)")));
  EXPECT_EQ(canonical_text(m.M(2, 2)), canonical_text(reader("ma*l^2")));
  const Decomposition& d = f.decomposition;
  ASSERT_EQ(d.M2tDs.rows(), 2u);
  EXPECT_EQ(canonical_text(d.M2tDs(0, 0)), canonical_text(reader("-l*ma*sin(psi)")));
  EXPECT_TRUE(d.M2tDs(1, 0).is_zero());
  for (const auto& det : d.det_M) EXPECT_FALSE(has_symbol_named(det, "theta")) << canonical_text(det);
}

// The same system written with cos(θ1 − θ2), sin(2θ1 − 2θ2) and multiplied out: the same verdicts
// and the same singular sets (they were "not computed" for the relative form).
TEST(TrigIdentities, RelativeAnglesGetTheVerdictsAndSetsOfTheMultipliedOutSpec) {
  const FrontHalf rel = analysed("relative_angles.yaml");
  const FrontHalf out = analysed("relative_expanded.yaml");
  expect_equal_matrices(rel.decomposition.Ds, rel.model, out.decomposition.Ds, out.model, "Ds");
  expect_equal_matrices(rel.decomposition.Hs, rel.model, out.decomposition.Hs, out.model, "Hs");
  EXPECT_EQ(rel.decomposition.beta_verdict, out.decomposition.beta_verdict);
  EXPECT_EQ(rel.decomposition.basis_valid(), out.decomposition.basis_valid());
  const Controllability a = analyse_controllability(rel.model, rel.decomposition);
  const Controllability b = analyse_controllability(out.model, out.decomposition);
  EXPECT_EQ(equations(a.constraint_singular_set), equations(b.constraint_singular_set));
  for (const bool lemma3 : {true, false}) {
    const RankCondition& x = lemma3 ? a.lemma3 : a.chow;
    const RankCondition& y = lemma3 ? b.lemma3 : b.chow;
    EXPECT_EQ(x.rank, y.rank);
    EXPECT_EQ(x.controllable, y.controllable);
    EXPECT_EQ(x.depth, y.depth);
    ASSERT_EQ(x.singular_set.size(), y.singular_set.size());
    for (std::size_t k = 0; k < x.singular_set.size(); ++k) {
      const auto sx = equations(x.singular_set[k]), sy = equations(y.singular_set[k]);
      EXPECT_EQ(sx, sy) << "order " << k;
    }
  }
  // Lemma 3's last span loses rank on the two curves θ1 − θ2 = ±π/2 (cos θ1 = ±sin θ2,
  // sin θ1 = ∓cos θ2), computed where the relative form was "not computed" before: the comparison
  // is not between empty or uncomputed sets.
  std::size_t curves = 0;
  for (const auto& order : a.lemma3.singular_set)
    for (const auto& z : order) {
      EXPECT_NE(z.status, ZeroSetStatus::not_computed) << z.reason;  // lower orders: not applicable
      curves += z.components.size();
      for (const auto& c : z.components) EXPECT_EQ(c.equations.size(), 2u);
    }
  EXPECT_EQ(curves, 2u);
}

double bisect_root(const std::function<double(double)>& f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    ((f(lo) < 0) == (f(m) < 0) ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

// The value of "theta = 1.89549" (or of "theta = 0").
double point_value(const std::string& point) { return std::stod(point.substr(point.find('=') + 1)); }

// (θ − 2 sin θ)(dx + dy): the row vanishes at θ = 0 and ±1.8954942670..., certified one root each.
TEST(TrigIdentities, ACoordinateInsideAndOutsideSinHasItsRootsCertified) {
  const FrontHalf f = analysed("transcendental_root.yaml");
  const Controllability c = analyse_controllability(f.model, f.decomposition);
  ASSERT_EQ(c.constraint_singular_set.size(), 1u);
  const ZeroSet& z = c.constraint_singular_set[0];
  ASSERT_EQ(z.status, ZeroSetStatus::computed) << z.reason;
  ASSERT_EQ(z.components.size(), 1u);
  const ZeroSetComponent& k = z.components[0];
  EXPECT_EQ(k.dimension, 0);
  EXPECT_EQ(k.in_bounds, "yes");
  EXPECT_TRUE(k.undecided.empty());
  EXPECT_TRUE(k.confirmed) << k.check;
  const double root = bisect_root([](double t) { return t - 2 * std::sin(t); }, 1, 3);
  ASSERT_EQ(k.real_points.size(), 3u);
  std::vector<double> got;
  for (const auto& p : k.real_points) got.push_back(point_value(p));
  std::sort(got.begin(), got.end());
  EXPECT_NEAR(got[0], -root, 1e-5);
  EXPECT_EQ(got[1], 0.0);
  EXPECT_NEAR(got[2], root, 1e-5);
}

// (θ + 2 + sin θ)(dx + dy) on θ ∈ [−1, 3]: no zero in the bounds (proved), none reported.
TEST(TrigIdentities, ACoordinateInsideAndOutsideSinWithoutRootsInTheBoundsHasNoPoint) {
  const auto g = [](double t) { return t + 2 + std::sin(t); };
  ASSERT_GT(g(-1), 0.0);  // and g' = 1 + cos θ ≥ 0: no zero on [−1, 3]
  const FrontHalf f = analysed("transcendental_none.yaml");
  const Controllability c = analyse_controllability(f.model, f.decomposition);
  ASSERT_EQ(c.constraint_singular_set.size(), 1u);
  const ZeroSet& z = c.constraint_singular_set[0];
  ASSERT_EQ(z.status, ZeroSetStatus::computed) << z.reason;
  for (const auto& k : z.components) {
    EXPECT_EQ(k.in_bounds, "no") << k.check;
    EXPECT_TRUE(k.real_points.empty());
    EXPECT_TRUE(k.undecided.empty());
  }
}

// (θ − sin θ) dx + (θ² − 1 + cos θ) dy: the only common zero is θ = 0 (θ = sin θ only there),
// decided exactly; the relaxation's points (±1, ±1, 0) are left out by Lindemann–Weierstrass.
TEST(TrigIdentities, RelaxedPointsThatNoAngleReachesAreLeftOutExactly) {
  const FrontHalf f = analysed("transcendental_common_zero.yaml");
  const Controllability c = analyse_controllability(f.model, f.decomposition);
  ASSERT_EQ(c.constraint_singular_set.size(), 1u);
  const ZeroSet& z = c.constraint_singular_set[0];
  ASSERT_EQ(z.status, ZeroSetStatus::computed) << z.reason;
  ASSERT_EQ(z.components.size(), 1u) << z.reason;
  EXPECT_EQ(z.components[0].real_points, std::vector<std::string>{"theta = 0"});
  EXPECT_EQ(z.components[0].in_bounds, "yes");
  EXPECT_TRUE(z.components[0].undecided.empty());
  EXPECT_TRUE(z.components[0].confirmed) << z.components[0].check;
  EXPECT_NE(z.reason.find("Lindemann"), std::string::npos) << z.reason;
  // Independently: θ − sin θ vanishes at 0 only (its derivative 1 − cos θ ≥ 0, zero only at 0 in
  // the bounds), and θ² − 1 + cos θ vanishes there too.
  EXPECT_EQ(0.0 * 0.0 - 1 + std::cos(0.0), 0.0);
  for (double t = -3.14; t < 3.14; t += 0.01)
    if (std::abs(t) > 1e-9) {
      EXPECT_GT(std::abs(t - std::sin(t)), 0.0) << t;
    }
}

// The same row's Lemma 3 span (order 1) loses rank on a curve of the relaxation, given by
// cos θ + θ sin θ − 1 = 0 and θ cos θ − sin θ + θ = 0: its points θ = ±2.3311… (common roots of
// both, found here by bisection of the first) are certified, θ = 0 exactly.
TEST(TrigIdentities, RootsOnACurveOfTheRelaxationAreCertifiedAgainstItsOtherBranches) {
  const FrontHalf f = analysed("transcendental_common_zero.yaml");
  const Controllability c = analyse_controllability(f.model, f.decomposition);
  const auto f1 = [](double t) { return std::cos(t) + t * std::sin(t) - 1; };
  const auto f2 = [](double t) { return t * std::cos(t) - std::sin(t) + t; };
  const double root = bisect_root(f1, 2, 3);
  ASSERT_LT(std::abs(f2(root)), 1e-12);  // a common root indeed
  bool found = false;
  for (const auto& z : c.lemma3.singular_set.at(1))
    for (const auto& k : z.components) {
      if (k.real_points.size() != 3) continue;
      std::vector<double> got;
      for (const auto& p : k.real_points) got.push_back(point_value(p));
      std::sort(got.begin(), got.end());
      EXPECT_NEAR(got[0], -root, 1e-5);
      EXPECT_EQ(got[1], 0.0);
      EXPECT_NEAR(got[2], root, 1e-5);
      EXPECT_EQ(k.in_bounds, "yes");
      found = true;
    }
  EXPECT_TRUE(found) << "no component with the three points";
}

}  // namespace trig_identities_test
}  // namespace pcdgen
