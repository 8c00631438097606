// Certified roots of p(θ, sin θ, cos θ) (analysis/transcendental_roots.hpp), checked against roots
// computed here by bisection on the double function.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "analysis/transcendental_roots.hpp"

namespace pcdgen {
namespace roots_test {

const GiNaC::symbol x("x"), S("S"), C("C");
constexpr double pi = 3.141592653589793;

double bisect_double(const std::function<double(double)>& f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    ((f(lo) < 0) == (f(m) < 0) ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

// Every certified box brackets a sign change of f (a simple root), and is narrow.
void expect_sign_changes(const TranscendentalRoots& r, const std::function<double(double)>& f) {
  for (const auto& b : r.roots) {
    EXPECT_LT(b.hi - b.lo, 1e-6) << b.lo << " " << b.hi;
    EXPECT_LE(f(b.lo) * f(b.hi), 0.0) << b.lo << " " << b.hi;
  }
}

TEST(TranscendentalRoots, ThetaEqualsTwoSinThetaHasThreeRootsInMinusPiPi) {
  const auto f = [](double t) { return t - 2 * std::sin(t); };
  const TranscendentalRoots r = isolate_roots(x - 2 * S, x, S, C, -pi, pi);
  ASSERT_EQ(r.roots.size(), 3u);
  EXPECT_TRUE(r.undecided.empty());
  EXPECT_TRUE(r.zero_is_root);
  const double root = bisect_double(f, 1, 3);
  EXPECT_NEAR(root, 1.895494267033981, 1e-12);
  EXPECT_LE(r.roots[0].lo, -root);
  EXPECT_GE(r.roots[0].hi, -root);
  EXPECT_LE(r.roots[1].lo, 0.0);
  EXPECT_GE(r.roots[1].hi, 0.0);
  EXPECT_LE(r.roots[2].lo, root);
  EXPECT_GE(r.roots[2].hi, root);
  expect_sign_changes(r, f);
}

TEST(TranscendentalRoots, PolynomialAndTrigonometricRootsAreBracketed) {
  const TranscendentalRoots quadratic = isolate_roots(x * x - 2, x, S, C, -3, 3);
  ASSERT_EQ(quadratic.roots.size(), 2u);
  EXPECT_FALSE(quadratic.zero_is_root);
  EXPECT_LE(quadratic.roots[1].lo, std::sqrt(2.0));
  EXPECT_GE(quadratic.roots[1].hi, std::sqrt(2.0));
  // cos θ = θ: one root, the Dottie number.
  const auto f = [](double t) { return std::cos(t) - t; };
  const TranscendentalRoots dottie = isolate_roots(C - x, x, S, C, -pi, pi);
  ASSERT_EQ(dottie.roots.size(), 1u);
  const double root = bisect_double(f, 0, 1);
  EXPECT_LE(dottie.roots[0].lo, root);
  EXPECT_GE(dottie.roots[0].hi, root);
  expect_sign_changes(dottie, f);
}

TEST(TranscendentalRoots, NoRootIsProvedWhereThereIsNone) {
  // θ + 2 + sin θ is increasing and positive on [-1, 3].
  const TranscendentalRoots r = isolate_roots(x + 2 + S, x, S, C, -1, 3);
  EXPECT_TRUE(r.roots.empty());
  EXPECT_TRUE(r.undecided.empty());
  EXPECT_TRUE(no_zero_in(x + 2 + S, x, S, C, -1, 3));
  // Its real root near -2.554 is found when the interval holds it.
  const TranscendentalRoots wider = isolate_roots(x + 2 + S, x, S, C, -4, 3);
  ASSERT_EQ(wider.roots.size(), 1u);
  EXPECT_NEAR(wider.roots[0].lo, bisect_double([](double t) { return t + 2 + std::sin(t); }, -4, -1), 1e-6);
  EXPECT_FALSE(no_zero_in(x + 2 + S, x, S, C, -4, 3));
}

// θ − sin θ has a triple root at 0: interval Newton cannot prove it single, so it must not be
// reported as a certified root, only as an undecided box (θ = 0 is known to be a root exactly).
TEST(TranscendentalRoots, AMultipleRootIsUndecidedNotCertified) {
  const TranscendentalRoots r = isolate_roots(x - S, x, S, C, -1, 1.5);
  EXPECT_TRUE(r.roots.empty());
  ASSERT_FALSE(r.undecided.empty());
  EXPECT_TRUE(r.zero_is_root);
  bool covers_zero = false;
  for (const auto& b : r.undecided) covers_zero |= b.lo <= 0 && b.hi >= 0;
  EXPECT_TRUE(covers_zero);
}

// 2 cos θ + θ sin θ − 2 = −θ⁴/12 + …: a fourfold root at 0 and no other in [−π, π] (negative
// elsewhere). The box left undecided around it must stay small: the rest of the interval is
// excluded, not given up.
TEST(TranscendentalRoots, AFourfoldRootLeavesOnlyASmallUndecidedBox) {
  const auto f = [](double t) { return 2 * std::cos(t) + t * std::sin(t) - 2; };
  for (double t = -3.1; t < 3.1; t += 0.05)
    if (std::abs(t) > 0.01) {
      ASSERT_LT(f(t), 0.0) << t;
    }
  const TranscendentalRoots r = isolate_roots(2 * C + x * S - 2, x, S, C, -pi, pi);
  EXPECT_TRUE(r.roots.empty());
  EXPECT_TRUE(r.zero_is_root);
  ASSERT_EQ(r.undecided.size(), 1u);
  EXPECT_LE(r.undecided[0].lo, 0.0);
  EXPECT_GE(r.undecided[0].hi, 0.0);
  EXPECT_LT(r.undecided[0].hi - r.undecided[0].lo, 1e-2);
}

TEST(TranscendentalRoots, ManyRootsOfAFastSine) {
  // sin θ · θ − 1/2 on [0, 20]: the roots of sin θ = 1/(2θ), two per period after the first.
  const auto f = [](double t) { return std::sin(t) * t - 0.5; };
  const TranscendentalRoots r = isolate_roots(S * x - GiNaC::numeric(1, 2), x, S, C, 0, 20);
  int changes = 0;
  for (int i = 0; i < 20000; ++i) changes += f(i * 1e-3) * f((i + 1) * 1e-3) < 0;
  EXPECT_EQ(static_cast<int>(r.roots.size()), changes);
  EXPECT_TRUE(r.undecided.empty());
  expect_sign_changes(r, f);
}

}  // namespace roots_test
}  // namespace pcdgen
