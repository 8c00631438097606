// exam_: positive definiteness over the shape bounds (analysis/definiteness.hpp), with verdicts
// derived by hand: the wheel whose radius l is a shape coordinate (Hs = 3/2 m l², M = diag(m,
// m l²/2, mr)) through zero and kept away from it, and matrices with closed-form leading minors
// on bounded, periodic and unbounded coordinates.
#include "analysis/definiteness.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/front_half.hpp"
#include "spec/diagnostic.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;

const std::string definiteness_specs = std::string(PCDGEN_SOURCE_DIR) + "/tests/analysis/specs/definiteness/";

const Claim& find_claim(const std::vector<Claim>& claims, const std::string& id) {
  for (const Claim& c : claims)
    if (c.id == id) return c;
  throw std::runtime_error("no claim " + id);
}

// The witness's value of the coordinate `symbol` (its plain substitution), as a double.
double witness_coordinate(const Witness& w, const ex& symbol) {
  for (const GiNaC::exmap& m : w.substitution) {
    const auto it = m.find(symbol);
    if (it != m.end()) return GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(it->second)).to_double();
  }
  throw std::runtime_error("the witness does not fix the coordinate");
}

TEST(Definiteness, WheelRadiusThroughZeroIsRefutedAtZeroAndGenerateRefuses) {
  const FrontHalf f = front_half(definiteness_specs + "wheel_radius_through_zero.yaml", FrontHalfOptions::analysis());
  const Decomposition& d = f.decomposition;
  const ex l = f.model.r[0].symbol;
  // By hand: Hs = 3/2 m l² has its only zero at l = 0, inside [−0.6, 0.6]; M's second pivot m l²/2 too.
  const Claim& hs = find_claim(d.prop1, "Hs_spd");
  EXPECT_EQ(hs.symbolic, Verdict::refuted);
  EXPECT_EQ(hs.holds(), Truth::no);
  ASSERT_TRUE(hs.witness);
  EXPECT_TRUE(hs.witness->exact);
  EXPECT_EQ(witness_coordinate(*hs.witness, l), 0.0) << hs.witness->point;
  EXPECT_EQ(hs.witness->value, "0");
  const Claim& M = find_claim(d.structure, "M_positive_definite");
  EXPECT_EQ(M.symbolic, Verdict::refuted);
  ASSERT_TRUE(M.witness);
  EXPECT_EQ(witness_coordinate(*M.witness, l), 0.0);
  // Hr = mr is a constant: proved.
  EXPECT_EQ(find_claim(d.prop1, "Hr_spd").symbolic, Verdict::proved);
  std::string why;
  EXPECT_EQ(d.theorems_2_3_apply(&why), Truth::no);
  EXPECT_NE(why.find("Hs_spd"), std::string::npos) << why;
  // generate (the control terms of the front half) refuses, naming the witness.
  try {
    front_half(definiteness_specs + "wheel_radius_through_zero.yaml");
    ADD_FAILURE() << "the control terms were derived for an Hs singular inside the bounds";
  } catch (const SpecErrors& e) {
    std::string all;
    for (const auto& err : e.errors()) all += std::string(err.what()) + "\n";
    EXPECT_NE(all.find("Hs is not symmetric positive definite inside the shape bounds"), std::string::npos) << all;
    EXPECT_NE(all.find("l = 0"), std::string::npos) << all;
  }
}

TEST(Definiteness, WheelRadiusAwayFromZeroIsProved) {
  const FrontHalf f =
      front_half(definiteness_specs + "wheel_radius_positive.yaml");  // control terms derived: no refusal
  const Decomposition& d = f.decomposition;
  EXPECT_EQ(find_claim(d.prop1, "Hs_spd").symbolic, Verdict::proved) << find_claim(d.prop1, "Hs_spd").undecided;
  EXPECT_EQ(find_claim(d.prop1, "Hr_spd").symbolic, Verdict::proved);
  EXPECT_EQ(find_claim(d.structure, "M_positive_definite").symbolic, Verdict::proved);
  EXPECT_EQ(d.theorems_2_3_apply(), Truth::yes);
  EXPECT_NE(find_claim(d.prop1, "Hs_spd").method.find("interval arithmetic"), std::string::npos);
}

// Matrices in the coordinates of one model: l ∈ [−0.6, 0.6] (bounded), theta (an unbounded
// angle), u (unbounded, not an angle).
struct ThreeShapes {
  FrontHalf f = front_half_of_text(R"(
system: three_shapes
parameters:
  m: {value: 1.0}
coordinates:
  s: [x, y]
  r: [l, theta, u]
kinetic_energy: m/2*(dx^2 + dy^2 + dl^2 + dtheta^2 + du^2)
constraints:
  - dy - l*dx
bounds:
  l: [-0.6, 0.6]
)",
                                   "three_shapes.yaml", FrontHalfOptions::analysis());
  const Model& model = f.model;
  ex l = model.r[0].symbol, theta = model.r[1].symbol, u = model.r[2].symbol;
  std::vector<unsigned> shape{0, 1, 2};
  Definiteness check(const matrix& A) const { return positive_definite_on_bounds(model, shape, A, "A"); }
};

TEST(Definiteness, ClosedFormMinorsOnABoundedCoordinate) {
  ThreeShapes c;
  // det = 1 − l² ≥ 0.64 on [−0.6, 0.6]: proved.
  EXPECT_EQ(c.check(matrix{{1, c.l}, {c.l, 1}}).verdict, Definite::proved);
  // det = 1 − 4 l² vanishes at l = ±1/2, inside: refuted, at a point where 1 − 4l² ≤ 0.
  const Definiteness r = c.check(matrix{{1, 2 * c.l}, {2 * c.l, 1}});
  ASSERT_EQ(r.verdict, Definite::refuted);
  ASSERT_TRUE(r.witness);
  const double at = witness_coordinate(*r.witness, c.l);
  EXPECT_GE(std::fabs(at), 0.5) << r.witness->point;
  EXPECT_LE(std::fabs(at), 0.6) << r.witness->point;
  EXPECT_NE(r.witness->entry.find("minor 2"), std::string::npos) << r.witness->entry;
  // (l − 1/3)² ≥ 0 with its zero at a rational point: found there.
  const Definiteness z = c.check(matrix{{GiNaC::pow(3 * c.l - 1, 2)}});
  ASSERT_EQ(z.verdict, Definite::refuted);
  EXPECT_DOUBLE_EQ(witness_coordinate(*z.witness, c.l), 1.0 / 3);
}

TEST(Definiteness, AZeroAtAnIrrationalPointIsNotDecidedNeverProved) {
  ThreeShapes c;
  // (5 l² − 1)² vanishes at l = ±1/√5 only: no rational witness exists, and no box around it is proved.
  const Definiteness r = c.check(matrix{{GiNaC::pow(5 * GiNaC::pow(c.l, 2) - 1, 2)}});
  EXPECT_EQ(r.verdict, Definite::not_decided);
  EXPECT_FALSE(r.witness);
  EXPECT_NE(r.undecided.find("unresolved"), std::string::npos) << r.undecided;
  EXPECT_NE(r.evidence.find("least pivot"), std::string::npos) << r.evidence;
  // With a margin it is proved: (5 l² − 1)² + 1/100 ≥ 1/100.
  EXPECT_EQ(c.check(matrix{{GiNaC::pow(5 * GiNaC::pow(c.l, 2) - 1, 2) + GiNaC::numeric(1, 100)}}).verdict,
            Definite::proved);
}

TEST(Definiteness, UnboundedAnglesRangeOverAPeriod) {
  ThreeShapes c;
  // det = 2 − cos²θ ≥ 1: proved over [−π, π], hence for every θ.
  const Definiteness p = c.check(matrix{{2, GiNaC::cos(c.theta)}, {GiNaC::cos(c.theta), 1}});
  EXPECT_EQ(p.verdict, Definite::proved);
  EXPECT_NE(p.method.find("[−π, π]"), std::string::npos) << p.method;
  // det = 1 − cos²θ = sin²θ vanishes at θ = 0: refuted there, on the unit circle (cos, sin) = (1, 0).
  const Definiteness r = c.check(matrix{{1, GiNaC::cos(c.theta)}, {GiNaC::cos(c.theta), 1}});
  ASSERT_EQ(r.verdict, Definite::refuted);
  EXPECT_NE(r.witness->point.find("(cos, sin) = (1, 0)"), std::string::npos) << r.witness->point;
}

TEST(Definiteness, AnUnboundedCoordinateThatIsNotAnAngleRangesOverTheLine) {
  ThreeShapes c;
  EXPECT_EQ(c.check(matrix{{1 + GiNaC::pow(c.u, 2)}}).verdict, Definite::proved);  // ≥ 1 for every u
  // 2 + u: negative for u < −2; interval arithmetic over (−∞, ∞) cannot prove it, and the points
  // tried (near 0) are positive: not decided, never proved.
  const Definiteness n = c.check(matrix{{2 + c.u}});
  EXPECT_EQ(n.verdict, Definite::not_decided);
  EXPECT_NE(n.undecided.find("unbounded"), std::string::npos) << n.undecided;
  // u itself: refuted at u = 0, a point of its (unbounded) domain.
  EXPECT_EQ(c.check(matrix{{c.u}}).verdict, Definite::refuted);
}

TEST(Definiteness, EigenvalueBoundIsCertifiedAndTight) {
  ThreeShapes c;
  // λmax([[2 + l, 0], [0, 1]]) = 2 + l ≤ 2.6 on [−0.6, 0.6]; start from a low guess of 2.5.
  const matrix A{{2 + c.l, 0}, {0, 1}}, I{{1, 0}, {0, 1}};
  const EigenvalueBound b = largest_eigenvalue_bound(c.model, c.shape, A, I, 2.5);
  ASSERT_TRUE(b.certified) << b.method;
  EXPECT_GE(b.value, 2.6);
  EXPECT_LE(b.value, 2.6 * 1.1);  // within the ladder's rungs of the sampled guess
  // Generalized: λ(A, B) with B = diag(1, 1/(1 + l²)) ≥ its values: 2 + l and 1 + l², ≤ 2.6.
  const matrix B{{1, 0}, {0, 1 / (1 + GiNaC::pow(c.l, 2))}};
  const EigenvalueBound g = largest_eigenvalue_bound(c.model, c.shape, A, B, 2.6);
  ASSERT_TRUE(g.certified) << g.method;
  EXPECT_GE(g.value, 2.6);
  EXPECT_LE(g.value, 2.6 * (1 + 1e-3));
  // Widened to contain a configuration outside the bounds (l = 1, a switching point): λ = 3 there.
  const EigenvalueBound w = largest_eigenvalue_bound(c.model, c.shape, A, I, 3.0, {{1.0, 0.0, 0.0}});
  ASSERT_TRUE(w.certified) << w.method;
  EXPECT_GE(w.value, 3.0);
}

}  // namespace
}  // namespace pcdgen
