// emit/system_bodies: the generated header's bodies as symbolic data, before any text. On the
// vertical coin (Sec. V-B) every value is held to a closed form derived here from the spec: q̇ = S v
// from the decomposition's S, v̇ = Sᵀτ / H_ii with H = diag(m ρ² + J, Ih) and Q = 0, the inverse
// pivots of the parameters alone, ϕs = ks/2 (x² + y² + φ²) and its gradient, the contact's normal
// force m g; every target is an entry of a named array, never text.
#include "emit/system_bodies.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "cli/pipeline.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

struct Coin {
  cli::Generated g = cli::generate_system(std::string(PCDGEN_SOURCE_DIR) + "/systems/vertical_coin.yaml");
  StoredPatterns patterns{g.model, g.decomposition, g.plan.terms()};
  SystemNames names{g.model, g.decomposition, g.plan.terms(), EmitChoices{}};
  SystemBodies bodies = system_bodies(g.model, g.decomposition, g.plan, names, patterns, EmitChoices{});

  ex parameter(const std::string& name) const {
    for (const auto& p : g.model.parameters)
      if (p.name.name == name) return p.name.symbol;
    ADD_FAILURE() << "no parameter " << name;
    return 0;
  }
  ex gain(const std::string& name) const {
    for (const auto& k : g.model.control.gains)
      if (k.name.name == name) return k.name.symbol;
    ADD_FAILURE() << "no gain " << name;
    return 0;
  }
};

// The symbol a body binds to entry base(i).
ex input(const FunctionBody& b, const std::string& base, long i) {
  for (const auto& in : b.inputs)
    if (in.source == entry(base, {i})) return in.symbol;
  ADD_FAILURE() << "no input " << base << "(" << i << ")";
  return 0;
}

// The body's values by target, each target a constant entry of a named array.
std::map<Indexed, ex> outputs_of(const FunctionBody& b) {
  std::map<Indexed, ex> out;
  for (const auto& o : b.outputs) {
    EXPECT_TRUE(o.target.has_value());
    if (!o.target) continue;
    EXPECT_TRUE(o.target->constant().has_value()) << o.target->text();
    EXPECT_TRUE(out.emplace(*o.target, o.value).second) << "written twice: " << o.target->text();
  }
  return out;
}

void expect_equal(const ex& a, const ex& b, const std::string& what) {
  EXPECT_TRUE(is_zero_exactly(a - b)) << what << ": " << a << " vs " << b;
}

TEST(SystemBodies, CoinDynamicsAreTheClosedForm) {
  const Coin coin;
  const Model& m = coin.g.model;
  const Decomposition& d = coin.g.decomposition;
  ASSERT_TRUE(coin.bodies.diagonal_inertia);
  ASSERT_TRUE(coin.bodies.diagonal_dynamics && coin.bodies.projected_diagonal_dynamics);
  EXPECT_FALSE(coin.bodies.stage_terms) << "one of the two stage bodies only";
  const FunctionBody& b = *coin.bodies.diagonal_dynamics;
  const auto out = outputs_of(b);
  const ex v0 = input(b, "v", 0), v1 = input(b, "v", 1);
  // q̇ = S v, entry by entry from the decomposition's S (sin θ and cos θ are given: sin0, cos0).
  for (unsigned i = 0; i < m.n(); ++i) {
    ex expected = d.S(i, 0) * v0 + d.S(i, 1) * v1;
    expected = expected.subs(coin.names.to_given_trig);
    const auto it = out.find(entry("dq", {i}));
    expect_equal(it == out.end() ? ex(0) : it->second, expected, "dq(" + std::to_string(i) + ")");
  }
  // Both pivots, m ρ² + J and Ih, are of the parameters alone: v̇_i = (Sᵀτ)_i · h_i, Q v = 0, and
  // parameter_terms() computes h_i = 1/H_ii once for each P.
  const ex mass = coin.parameter("m"), J = coin.parameter("J"), Ih = coin.parameter("Ih"), rho = coin.parameter("rho");
  const ex h0 = input(b, "c.inverse_pivot", 0), h1 = input(b, "c.inverse_pivot", 1);
  const ex u0 = input(b, "u", 0), u1 = input(b, "u", 1);
  // The decomposition's v0 is φ̇ up to its scale S(2, 0): Sᵀτ = (S(2, 0) u_roll, u_steer).
  expect_equal(out.at(entry("dv", {0})), d.S(2, 0) * u0 * h0, "dv(0)");
  expect_equal(out.at(entry("dv", {1})), u1 * h1, "dv(1)");
  EXPECT_EQ(coin.bodies.constant_pivots, 2u);
  const auto inverse = outputs_of(coin.bodies.parameter_terms);
  expect_equal(inverse.at(entry("c.inverse_pivot", {0})), 1 / (d.S(2, 0) * d.S(2, 0) * (mass * rho * rho + J)), "1/Hs");
  expect_equal(inverse.at(entry("c.inverse_pivot", {1})), 1 / Ih, "1/Hr");
  // The projected body reads Sᵀτ as given: us(0), ur(0).
  const FunctionBody& p = *coin.bodies.projected_diagonal_dynamics;
  const auto projected = outputs_of(p);
  expect_equal(projected.at(entry("dv", {0})), input(p, "us", 0) * input(p, "c.inverse_pivot", 0), "projected dv(0)");
  expect_equal(projected.at(entry("dv", {1})), input(p, "ur", 0) * input(p, "c.inverse_pivot", 1), "projected dv(1)");
}

TEST(SystemBodies, CoinPotentialAndContactAreTheSpecs) {
  const Coin coin;
  const Model& m = coin.g.model;
  const ex ks = coin.gain("ks");
  const ex x = m.s[0].symbol, y = m.s[1].symbol, phi = m.s[2].symbol;
  const ex expected = ks / 2 * (x * x + y * y + phi * phi);
  // ϕs is returned: one output without a target.
  ASSERT_EQ(coin.bodies.phi_s.body.outputs.size(), 1u);
  EXPECT_FALSE(coin.bodies.phi_s.body.outputs[0].target.has_value());
  expect_equal(coin.bodies.phi_s.body.outputs[0].value, expected, "phi_s");
  expect_equal(coin.bodies.phi_s.phi, expected, "the potential the edge loop proves against");
  const auto gradient = outputs_of(coin.bodies.phi_s_gradient.body);
  for (unsigned i = 0; i < m.ns(); ++i)
    expect_equal(gradient.at(entry("grad", {i})), ks * m.s[i].symbol, "grad(" + std::to_string(i) + ")");
  // The Hessian by its pattern: ks on the diagonal, three stored values.
  const auto derivatives = outputs_of(coin.bodies.phi_s_derivatives.body);
  for (long k = 0; k < 3; ++k) expect_equal(derivatives.at(entry("hess.values", {k}, '[')), ks, "hess");
  // The traction block's one contact: N = m g.
  ASSERT_TRUE(coin.bodies.traction.has_value());
  const auto traction = outputs_of(coin.bodies.traction->normal);
  expect_equal(traction.at(entry("normal", {0})), coin.parameter("m") * ex(981) / 100, "normal");
  EXPECT_TRUE(coin.bodies.traction->normal_fixed);  // m g: the simulator evaluates it once per run
  for (const auto& o : coin.bodies.traction->force2.outputs) ASSERT_EQ(o.target->text().rfind("force2(", 0), 0u);
  // Sec. IV-D's ∂Qsr/∂θk, one matrix per uncertain parameter when the structure is proved: an
  // entry of one of several matrices, dQ[k](i, j).
  if (coin.bodies.qsr_parameter_derivatives)
    for (const auto& o : coin.bodies.qsr_parameter_derivatives->outputs) {
      ASSERT_TRUE(o.target && o.target->element);
      EXPECT_EQ(o.target->text().rfind("dQ[", 0), 0u);
    }
}

// A normal force that varies with the configuration (here, made up, with the heading θ) is not
// fixed: the simulator must evaluate it at every sample.
TEST(SystemBodies, NormalForceOfTheConfigurationIsNotFixed) {
  std::ifstream in(std::string(PCDGEN_SOURCE_DIR) + "/systems/wmr.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string spec = text.str();
  const std::string fixed = "normal: m*9.81*0.1/(2*(d + 0.1))";
  for (std::size_t at = spec.find(fixed); at != std::string::npos; at = spec.find(fixed, at + 1))
    spec.replace(at, fixed.size(), "normal: m*9.81*0.1/(2*(d + 0.1))*(1 + cos(theta)/2)");
  const std::string path = ::testing::TempDir() + "/wmr_heading_load.yaml";
  std::ofstream(path) << spec;
  const cli::Generated g = cli::generate_system(path);
  const StoredPatterns patterns{g.model, g.decomposition, g.plan.terms()};
  const SystemNames names{g.model, g.decomposition, g.plan.terms(), EmitChoices{}};
  const SystemBodies bodies = system_bodies(g.model, g.decomposition, g.plan, names, patterns, EmitChoices{});
  ASSERT_TRUE(bodies.traction.has_value());
  EXPECT_FALSE(bodies.traction->normal_fixed);
  ASSERT_EQ(bodies.traction->normal.outputs.size(), 2u);
  const ex theta = g.model.r[0].symbol;
  for (const auto& o : bodies.traction->normal.outputs) EXPECT_TRUE(o.value.has(theta)) << o.value;
}

TEST(SystemBodies, EntriesPrintAsCxxOnlyWhenRendered) {
  EXPECT_EQ(entry("q", {3}).text(), "q(3)");
  EXPECT_EQ(entry("M", {2, 5}).text(), "M(2, 5)");
  EXPECT_EQ(entry("k.S.values", {5}, '[').text(), "k.S.values[5]");
  EXPECT_EQ(whole("P.p_c").text(), "P.p_c");
  EXPECT_EQ((Indexed{"dQ", 1, '(', {{0, 0, "", "", 0}, {2, 0, "", "", 0}}}).text(), "dQ[1](0, 2)");
  EXPECT_EQ(at_variable("q", '(', {1}, {2}, "agent").text(), "q(2 * agent + 1)");
  EXPECT_EQ(at_variable("grad", '(', {0, 4}, {1, 0}, "a").text(), "grad(a, 4)");
  EXPECT_EQ((Indexed{"hess.values", std::nullopt, '[', {{0, 1, "e", "hess_at0", 2}}}).text(),
            "hess.values[hess_at0[e][2]]");
  EXPECT_EQ(at_variable("q", '(', {1}, {2}, "agent").constant(), std::nullopt);
  EXPECT_EQ(entry("M", {2, 5}).constant(), (Index{2, 5}));
}

}  // namespace
}  // namespace pcdgen
