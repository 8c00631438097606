// emit/edge_loop: a potential over a graph's edges becomes loops over classes of edges only when
// each edge is proved to be the class's first with the names replaced, and its gradient and Hessian
// agree exactly with the ones given; otherwise nothing is emitted (the caller writes it unrolled).
#include "emit/edge_loop.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;
using GiNaC::symbol;

// Robots k = 0 … N − 1 at (xk, yk) = (q(2k), q(2k + 1)); s = (x0, y0, x1, y1, ...).
struct Ring {
  int N;
  std::vector<symbol> x, y;
  std::vector<ex> s;
  FunctionBody body;
  AgentOf agent_of;
  symbol ks{"ks"};
  explicit Ring(int robots) : N(robots) {
    for (int k = 0; k < N; ++k) {
      x.emplace_back("x" + std::to_string(k + 1));
      y.emplace_back("y" + std::to_string(k + 1));
      body.inputs.push_back({x[k], "q_x" + std::to_string(k + 1), entry("q", {2 * k})});
      body.inputs.push_back({y[k], "q_y" + std::to_string(k + 1), entry("q", {2 * k + 1})});
      agent_of[x[k]] = agent_of[y[k]] = k;
      s.push_back(x[k]);
      s.push_back(y[k]);
    }
    body.fixed_names[ks] = whole("G.g_ks");
  }
  // ks/2 Σ ‖p_k − p_{k+1} − o_k‖² around the ring, offset (offset(k), 0) on edge (k, k + 1).
  template <class Offset>
  ex potential(Offset offset) const {
    ex sum = 0;
    for (int k = 0; k < N; ++k) {
      const int j = (k + 1) % N;
      sum += pow(x[k] - x[j] - offset(k), 2) + pow(y[k] - y[j], 2);
    }
    return ks / 2 * sum;
  }
  matrix gradient(const ex& phi) const {
    matrix g(s.size(), 1);
    for (std::size_t i = 0; i < s.size(); ++i) g(i, 0) = phi.diff(GiNaC::ex_to<symbol>(s[i]));
    return g;
  }
  matrix hessian(const ex& phi, std::vector<std::pair<unsigned, unsigned>>& pattern) const {
    matrix h(s.size(), s.size());
    for (unsigned i = 0; i < s.size(); ++i)
      for (unsigned j = 0; j < s.size(); ++j) {
        h(i, j) = phi.diff(GiNaC::ex_to<symbol>(s[i])).diff(GiNaC::ex_to<symbol>(s[j]));
        if (!h(i, j).is_zero()) pattern.emplace_back(i, j);
      }
    return h;
  }
};

bool emitted(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(EdgeLoop, RingWithEqualOffsetsLoopsOverItsEdgesAndWritesTheClosingEdgeOut) {
  const Ring r(5);
  // Robots on a line one apart: every edge (k, k + 1) has offset 1, the closing edge (5, 1) −4.
  const ex phi = r.potential([&](int k) { return k + 1 < r.N ? 1 : -(r.N - 1); });
  EdgeOutputs value;
  value.value = true;
  const auto code = render_over_edges(r.body, phi, value, r.agent_of, r.N);
  ASSERT_TRUE(code.has_value());
  EXPECT_TRUE(emitted(*code, "std::array<std::array<int, 2>, 4> edges0 = {{{0, 1}, {1, 2}, {2, 3}, {3, 4}}};"))
      << *code;
  EXPECT_TRUE(emitted(*code, "const double q_x1 = q(2 * a);")) << *code;
  EXPECT_TRUE(emitted(*code, "const double q_y2 = q(2 * b + 1);")) << *code;
  EXPECT_TRUE(emitted(*code, "q_x5")) << "the closing edge, written out: " << *code;
  EXPECT_TRUE(emitted(*code, "return phi;")) << *code;
}

TEST(EdgeLoop, GradientAndHessianAreScatteredFromTheEdgeAndChecked) {
  const Ring r(4);
  const ex phi = r.potential([](int) { return 0; });  // every edge alike: one class, no edge written out
  std::vector<std::pair<unsigned, unsigned>> pattern;
  const matrix grad = r.gradient(phi), hess = r.hessian(phi, pattern);
  EdgeOutputs out;
  out.s = r.s;
  out.gradient = grad;
  out.hessian = hess;
  out.hessian_pattern = pattern;
  const auto code = render_over_edges(r.body, phi, out, r.agent_of, r.N);
  ASSERT_TRUE(code.has_value());
  EXPECT_TRUE(emitted(*code, "grad(2 * a) +=")) << *code;
  EXPECT_TRUE(emitted(*code, "grad(2 * b + 1) +=")) << *code;
  EXPECT_TRUE(emitted(*code, "hess.values[hess_at0[e][0]] +=")) << *code;
  EXPECT_FALSE(emitted(*code, "q_x3")) << "edge (1, 2)'s names only: " << *code;

  // A gradient that is not ϕs's (one entry off by a term) is refused, not emitted.
  matrix wrong = grad;
  wrong(3, 0) = wrong(3, 0) + r.ks * r.x[0];
  out.gradient = wrong;
  EXPECT_FALSE(render_over_edges(r.body, phi, out, r.agent_of, r.N).has_value());
  // So is a Hessian pattern that lacks an entry an edge writes.
  out.gradient = grad;
  out.hessian_pattern.erase(out.hessian_pattern.begin());
  EXPECT_FALSE(render_over_edges(r.body, phi, out, r.agent_of, r.N).has_value());
}

TEST(EdgeLoop, EdgesThatAllDifferOrNoEdgesAtAllGiveNoLoop) {
  const Ring r(4);
  EdgeOutputs value;
  value.value = true;
  // Offsets 1, 2, 3, 4: no two edges alike.
  EXPECT_FALSE(render_over_edges(r.body, r.potential([](int k) { return k + 1; }), value, r.agent_of, r.N));
  // A potential of each robot alone has no edge.
  ex own = 0;
  for (int k = 0; k < r.N; ++k) own += pow(r.x[k], 2);
  EXPECT_FALSE(render_over_edges(r.body, own, value, r.agent_of, r.N));
  // ϕs not of the form c · Σ terms (a product of two agents' sums).
  EXPECT_FALSE(render_over_edges(r.body, (r.x[0] + r.x[1]) * (r.y[2] + r.y[3]), value, r.agent_of, r.N));
}

}  // namespace
}  // namespace pcdgen
