// emit/agent_loop: a body becomes one agent's terms in a loop only when that is proved (same
// expressions under the agent renaming, indices affine in the agent); otherwise it stays unrolled.
#include "emit/agent_loop.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::symbol;

// Three robots: heading θk = q(6 + k), speed vk = v(k), mass mk = P.p_m[k] (0-based k).
struct Robots {
  static constexpr int N = 3;
  std::vector<symbol> th, v, m;
  FunctionBody body;
  AgentOf agent_of;
  Robots() {
    for (int k = 0; k < N; ++k) {
      th.emplace_back("th" + std::to_string(k + 1));
      v.emplace_back("v" + std::to_string(k));
      m.emplace_back("m" + std::to_string(k + 1));
      body.inputs.push_back({th[k], "q_th" + std::to_string(k + 1), entry("q", {6 + k})});
      body.inputs.push_back({v[k], "v" + std::to_string(k), entry("v", {k})});
      body.fixed_names[m[k]] = entry("P.p_m", {k}, '[');
      agent_of[th[k]] = agent_of[v[k]] = agent_of[m[k]] = k;
    }
  }
  // dq(2k) = vk cos θk, dq(2k + 1) = vk sin θk, dv(k) = value(k).
  template <class Value>
  void outputs(Value value) {
    for (int k = 0; k < N; ++k) {
      body.outputs.push_back({entry("dq", {2 * k}), v[k] * GiNaC::cos(th[k])});
      body.outputs.push_back({entry("dq", {2 * k + 1}), v[k] * GiNaC::sin(th[k])});
      body.outputs.push_back({entry("dv", {k}), value(k)});
    }
  }
};

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(AgentLoop, IdenticalAgentsRunInOneLoop) {
  Robots r;
  r.outputs([&](int k) { return pow(r.v[k], 2) / r.m[k]; });
  const auto code = render_over_agents(r.body, r.agent_of, Robots::N);
  ASSERT_TRUE(code.has_value());
  EXPECT_TRUE(contains(*code, "for (int agent = 0; agent < 3; ++agent) {")) << *code;
  EXPECT_TRUE(contains(*code, "const double q_th1 = q(agent + 6);")) << *code;
  EXPECT_TRUE(contains(*code, "dq(2 * agent + 1) =")) << *code;
  EXPECT_TRUE(contains(*code, "P.p_m[agent]")) << *code;
  EXPECT_FALSE(contains(*code, "th2")) << "agent 2's names must not appear: " << *code;
  EXPECT_FALSE(contains(*code, "dv(1)")) << *code;
}

TEST(AgentLoop, EqualValuesInAnotherFormAreProvedEqual) {
  Robots r;
  // Agent 2's (v + 1)² expanded: the same function, another expression.
  r.outputs([&](int k) { return k == 1 ? ex(pow(r.v[k], 2) + 2 * r.v[k] + 1) : ex(pow(r.v[k] + 1, 2)); });
  EXPECT_TRUE(render_over_agents(r.body, r.agent_of, Robots::N).has_value());
}

TEST(AgentLoop, AgentThatDiffersKeepsTheBodyUnrolled) {
  Robots r;
  r.outputs([&](int k) { return k == 2 ? ex(pow(r.v[k], 2) / r.m[k] + 1) : ex(pow(r.v[k], 2) / r.m[k]); });
  EXPECT_FALSE(render_over_agents(r.body, r.agent_of, Robots::N).has_value());
}

TEST(AgentLoop, IndicesNotAffineInTheAgentKeepTheBodyUnrolled) {
  Robots r;
  r.outputs([&](int k) { return r.v[k] / r.m[k]; });
  r.body.outputs.back().target = entry("dv", {5});  // agent 3's dv at 5, not at 2
  EXPECT_FALSE(render_over_agents(r.body, r.agent_of, Robots::N).has_value());
  Robots s;
  s.outputs([&](int k) { return s.v[k] / s.m[k]; });
  s.body.inputs.back().source = entry("v", {7});  // agent 3 reads its speed from v(7)
  EXPECT_FALSE(render_over_agents(s.body, s.agent_of, Robots::N).has_value());
}

TEST(AgentLoop, CouplingsAndSharedValuesFollowTheLoop) {
  Robots r;
  r.outputs([&](int k) { return r.v[k] / r.m[k]; });
  const symbol c("c");
  r.body.fixed_names[c] = whole("P.p_c");
  r.body.outputs.push_back({entry("w", {0}), r.v[0] - r.v[1]});  // couples agents 1 and 2
  for (int k = 0; k < Robots::N; ++k) r.body.outputs.push_back({entry("one", {3 * k + 1}), 2 * c});
  r.body.outputs.push_back({entry("lone", {4}), c});  // written once: not a run over the agents
  const auto code = render_over_agents(r.body, r.agent_of, Robots::N);
  ASSERT_TRUE(code.has_value());
  EXPECT_TRUE(contains(*code, "one(3 * agent + 1) =")) << *code;
  EXPECT_TRUE(contains(*code, "w(0) = v0 - v1;")) << *code;
  EXPECT_TRUE(contains(*code, "lone(4) = P.p_c;")) << *code;
  EXPECT_LT(code->find("for (int agent"), code->find("w(0)")) << "couplings come after the loop";
}

// A value of the parameters alone written for every agent (a block determinant's bound) is
// computed once, before the loop; a multiple of a name stays in place.
TEST(AgentLoop, ValuesOfNoAgentAreComputedBeforeTheLoop) {
  Robots r;
  r.outputs([&](int k) { return r.v[k] / r.m[k]; });
  const symbol c("c");
  r.body.fixed_names[c] = whole("P.p_c");
  for (int k = 0; k < Robots::N; ++k) {
    r.body.outputs.push_back({entry("bound", {k}), 2 * sqrt(c)});
    r.body.outputs.push_back({entry("det", {k}), -c});
  }
  const auto code = render_over_agents(r.body, r.agent_of, Robots::N);
  ASSERT_TRUE(code.has_value());
  const auto loop = code->find("for (int agent");
  const auto sqrt_at = code->find("std::sqrt(P.p_c)");
  ASSERT_NE(sqrt_at, std::string::npos) << *code;
  EXPECT_LT(sqrt_at, loop) << *code;
  EXPECT_EQ(code->find("std::sqrt", sqrt_at + 1), std::string::npos) << "computed once: " << *code;
  EXPECT_TRUE(contains(*code, "det(agent) = -P.p_c;")) << *code;
}

TEST(AgentLoop, ScalarResultsAndSingleSystemsStayUnrolled) {
  Robots r;
  r.outputs([&](int k) { return r.v[k]; });
  r.body.outputs.push_back({std::nullopt, r.v[0] + r.v[1] + r.v[2]});
  EXPECT_FALSE(render_over_agents(r.body, r.agent_of, Robots::N).has_value());
  Robots s;
  s.outputs([&](int k) { return s.v[k]; });
  EXPECT_FALSE(render_over_agents(s.body, s.agent_of, 1).has_value());
}

}  // namespace
}  // namespace pcdgen
