// exam_: Lemma 3 and Chow (Sec. IV-C) on the paper's systems and on an integrable constraint.
#include <gtest/gtest.h>

#include "analysis/controllability.hpp"
#include "analysis/excitation.hpp"
#include "analysis/front_half.hpp"
#include "analysis/rank_certificate.hpp"
#include "io/text.hpp"

namespace pcdgen {
namespace {

struct Result {
  Model model;
  Decomposition d;
  Controllability c;
};

Result analyse(FrontHalf f) {
  Controllability c = analyse_controllability(f.model, f.decomposition);
  return {std::move(f.model), std::move(f.decomposition), std::move(c)};
}

Result from_text(const std::string& text, const std::string& file) {
  return analyse(front_half_of_text(text, file, FrontHalfOptions::analysis()));
}

// Each component of the sets as its equations, "a = 0, b = 1".
std::vector<std::string> components(const std::vector<ZeroSet>& sets) {
  std::vector<std::string> out;
  for (const auto& z : sets) {
    EXPECT_NE(z.status, ZeroSetStatus::not_computed) << z.reason;
    for (const auto& c : z.components) out.push_back(joined(c.equations));
  }
  return out;
}

Result from_file(const std::string& name) {
  return analyse(front_half(std::string(PCDGEN_SOURCE_DIR) + "/systems/" + name, FrontHalfOptions::analysis()));
}

TEST(Controllability, HoppingRobotOrderOneDegeneratesAtZeroLegLengthAndOrderTwoRestoresIt) {
  const Result r = from_file("hopping_robot.yaml");
  EXPECT_TRUE(r.c.lemma3.controllable);
  EXPECT_EQ(r.c.lemma3.rank, 2u);
  ASSERT_GE(r.c.lemma3.growth.size(), 3u);
  EXPECT_EQ(r.c.lemma3.growth[0], 1u);  // Ds alone spans a line
  EXPECT_EQ(r.c.lemma3.growth[1], 2u);  // with ∂Ds/∂l: the plane, for l ≠ 0
  EXPECT_EQ(components(r.c.lemma3.singular_set[1]), std::vector<std::string>{"l = 0"});
  EXPECT_TRUE(components(r.c.lemma3.singular_set[2]).empty());  // ∂²Ds/∂l² = [2 ml; 0] restores rank at l = 0
  ASSERT_EQ(r.c.lemma3.singular_set[1].size(), 1u);
  const ZeroSetComponent& c = r.c.lemma3.singular_set[1][0].components.at(0);
  EXPECT_EQ(c.dimension, 0);
  EXPECT_TRUE(c.confirmed) << c.check;
  EXPECT_EQ(c.in_bounds, "no");  // the spec bounds l to [0.5, 1.5]
  // ... while M itself is singular there: det M = Ib ml² l².
  EXPECT_TRUE(r.d.det_M[0].has(r.model.r[0].symbol));
}

TEST(Controllability, VerticalCoinHasRankThreeEverywhere) {
  const Result r = from_file("vertical_coin.yaml");
  EXPECT_TRUE(r.c.lemma3.controllable);
  EXPECT_EQ(r.c.lemma3.rank, 3u);
  for (const auto& order : r.c.lemma3.singular_set) EXPECT_TRUE(components(order).empty());
}

TEST(Controllability, OneWmrHasRankTwoAndTheFormationTwoN) {
  EXPECT_EQ(from_file("wmr.yaml").c.lemma3.rank, 2u);
  const Result f = from_file("wmr_formation4.yaml");
  EXPECT_EQ(f.c.lemma3.rank, 8u);
  EXPECT_EQ(f.c.lemma3.dimension, 8u);
  EXPECT_TRUE(f.c.lemma3.controllable);
}

TEST(Controllability, AConstraintThatVanishesAtZeroLegLengthIsReportedBesideTheVerdict) {
  // l dx1 + l² dx2 = 0: both coefficients vanish at l = 0 (gcd of the 1x1 minors l and l² is l).
  const Result r = from_text(R"(
system: degenerate_constraint
parameters: {m: 1.0}
coordinates: {s: [x1, x2], r: [l]}
kinetic_energy: m/2*(dx1^2 + dx2^2 + dl^2)
constraints: [l*dx1 + l^2*dx2]
bounds: {l: [0.5, 2]}
)",
                             "degenerate.yaml");
  EXPECT_EQ(components(r.c.constraint_singular_set), std::vector<std::string>{"l = 0"});
  EXPECT_TRUE(components(from_file("vertical_coin.yaml").c.constraint_singular_set).empty());
}

TEST(Controllability, AnIntegrableConstraintIsNotControllableAndNamesTheInvariantDirection) {
  const Result r = from_text(R"(
system: integrable
parameters: {m: 1.0, I: 0.1}
coordinates: {s: [x1, x2], r: [th]}
kinetic_energy: m/2*(dx1^2 + dx2^2) + I/2*dth^2
constraints: [dx1 - dx2]
)",
                             "integrable.yaml");
  EXPECT_FALSE(r.c.lemma3.controllable);
  EXPECT_FALSE(r.c.chow.controllable);
  EXPECT_EQ(r.c.lemma3.rank, 1u);
  ASSERT_EQ(r.c.lemma3.invariant_directions.size(), 1u);
  EXPECT_NE(r.c.lemma3.invariant_directions[0].find("x1"), std::string::npos);
  EXPECT_NE(r.c.lemma3.invariant_directions[0].find("(-1)*x2"), std::string::npos);
}

TEST(Controllability, Lemma3AndChowAgreeOnEverySystem) {
  for (const char* name :
       {"hopping_robot.yaml", "vertical_coin.yaml", "wmr.yaml", "wmr_formation4.yaml", "wmr_experiment3.yaml"}) {
    SCOPED_TRACE(name);
    const Result r = from_file(name);
    EXPECT_TRUE(r.c.agree);
    EXPECT_TRUE(r.c.chow.controllable);
    EXPECT_EQ(r.c.chow.dimension, r.model.n());
  }
}

// Theorem 4: the coin's three headings separate the switching manifolds; one heading alone cannot
// (Ds(θ)ᵀK has rank 1 < 3), and neither can a constant "profile".
TEST(Excitation, CoinSwitchingSetSeparatesAndASingleHeadingDoesNot) {
  const Result r = from_file("vertical_coin.yaml");
  const Excitation e = analyse_excitation(r.model, r.d);
  ASSERT_TRUE(e.switching_set.evaluated);
  EXPECT_TRUE(e.switching_set.full_rank);
  EXPECT_GT(e.switching_set.margin, 0.0);
  EXPECT_TRUE(e.profile.full_rank);
  const std::string single = R"(
system: coin_one_heading
parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}
coordinates: {s: [x, y, phi], r: [theta]}
kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2
constraints: [dx - rho*cos(theta)*dphi, dy - rho*sin(theta)*dphi]
control:
  target: {x: 0, y: 0, phi: 0, theta: 0}
  potential: ks/2*(x^2 + y^2 + phi^2)
  gains: {ks: 50}
  pbvc: {profile: {theta: 0.3}}
  pbsc: {switching: [{theta: 0}]}
)";
  const Result one = from_text(single, "one.yaml");
  const Excitation e1 = analyse_excitation(one.model, one.d);
  EXPECT_FALSE(e1.switching_set.full_rank);
  EXPECT_FALSE(e1.profile.full_rank);
  EXPECT_NEAR(e1.switching_set.margin, 0.0, 1e-9);
}

// The second proof of every rank: exact rational arithmetic at a rational point.
TEST(RankCertificate, EverySystemsRankIsCertifiedAtARationalPoint) {
  for (const char* name :
       {"hopping_robot.yaml", "vertical_coin.yaml", "wmr.yaml", "wmr_formation4.yaml", "wmr_experiment3.yaml"}) {
    const Result r = from_file(name);
    EXPECT_TRUE(r.c.lemma3.certified()) << name;
    EXPECT_TRUE(r.c.chow.certified()) << name;
  }
}

TEST(RankCertificate, HoppingRobotMinorIsTwoMlIbL) {
  // det [Ds, ∂Ds/∂l] = det [[ml l², 2 ml l], [−Ib, 0]] = 2 ml Ib l; ml = 1, Ib = 1/2, at l = 5/8.
  const Result r = from_file("hopping_robot.yaml");
  ASSERT_EQ(r.c.lemma3.certificates.size(), 1u);
  const RankCertificate& c = r.c.lemma3.certificates[0];
  ASSERT_TRUE(c.certifies()) << c.reason;
  EXPECT_EQ(c.point, "l = 5/8");
  EXPECT_EQ(c.minor, "5/8");
}

TEST(RankCertificate, AClaimBelowTheTrueRankIsRefuted) {
  // The coin's Ds and its first two θ-derivatives have rank 3; a claim of 2 must not certify.
  const Result r = from_file("vertical_coin.yaml");
  const GiNaC::ex th = r.model.r[0].symbol;
  std::vector<std::vector<GiNaC::ex>> cols(3);
  for (unsigned i = 0; i < 3; ++i) {
    cols[0].push_back(r.d.Ds(i, 0));
    cols[1].push_back(r.d.Ds(i, 0).diff(GiNaC::ex_to<GiNaC::symbol>(th)));
    cols[2].push_back(r.d.Ds(i, 0).diff(GiNaC::ex_to<GiNaC::symbol>(th), 2));
  }
  const RankCertificate c = certify_rank(r.model, cols, 3, 2);
  EXPECT_TRUE(c.found);
  EXPECT_EQ(c.rank, 3u);
  EXPECT_FALSE(c.certifies());
}

}  // namespace
}  // namespace pcdgen
