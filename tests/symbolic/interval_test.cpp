// exam_: outward-rounded interval arithmetic (symbolic/interval.hpp) against closed forms: every
// enclosure contains the values sampled over its box; simple cases are tight (x² over [−1, 2] is
// [0, 4], sin over a range crossing π/2 reaches 1 exactly); what is undefined somewhere in the box
// has no enclosure.
#include "symbolic/interval.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace pcdgen {
namespace {

using GiNaC::ex;

const GiNaC::symbol x("x"), y("y");
constexpr double inf = std::numeric_limits<double>::infinity();

Interval over(const ex& e, Interval ix, Interval iy = {0, 0}) { return interval_of(e, {{x, ix}, {y, iy}}); }

std::optional<Interval> maybe(const ex& e, Interval ix) { return IntervalExpression(e, {x})({ix}); }

// |a − b| within a few ulps of their size: the enclosure is the closed form, widened by rounding only.
void expect_close(double a, double b) { EXPECT_NEAR(a, b, 1e-14 * std::max(1.0, std::fabs(b))); }

TEST(Interval, EnclosesEverySampledValue) {
  struct Case {
    ex e;
    double (*f)(double, double);
  };
  const Case cases[] = {
      {GiNaC::pow(x, 2) - 2 * x * y + GiNaC::sin(x) * GiNaC::cos(y),
       [](double a, double b) { return a * a - 2 * a * b + std::sin(a) * std::cos(b); }},
      {GiNaC::pow(x, 3) / (y + 3) - GiNaC::sqrt(y + 1),
       [](double a, double b) { return a * a * a / (b + 3) - std::sqrt(b + 1); }},
      {GiNaC::cos(2 * x - y) * GiNaC::exp(y / 3) + GiNaC::log(y + 2),
       [](double a, double b) { return std::cos(2 * a - b) * std::exp(b / 3) + std::log(b + 2); }},
      {GiNaC::tan(x / 8) * GiNaC::pow(y, -2), [](double a, double b) { return std::tan(a / 8) / (b * b); }},
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  for (const Case& c : cases) {
    for (int box = 0; box < 40; ++box) {
      const double a = -4 + 8 * unit(rng), b = 0.3 + 2 * unit(rng);
      const Interval ix{a, a + 3 * unit(rng)}, iy{b, b + unit(rng)};
      const Interval e = over(c.e, ix, iy);
      for (int k = 0; k < 200; ++k) {
        const double px = ix.lo + (ix.hi - ix.lo) * unit(rng), py = iy.lo + (iy.hi - iy.lo) * unit(rng);
        const double v = c.f(px, py);
        EXPECT_LE(e.lo, v) << c.e << " at " << px << ", " << py;
        EXPECT_GE(e.hi, v) << c.e << " at " << px << ", " << py;
      }
      // the corners too: closed boxes
      for (double px : {ix.lo, ix.hi})
        for (double py : {iy.lo, iy.hi}) {
          EXPECT_LE(e.lo, c.f(px, py));
          EXPECT_GE(e.hi, c.f(px, py));
        }
    }
  }
}

TEST(Interval, PowersAreTight) {
  const Interval sq = over(GiNaC::pow(x, 2), {-1, 2});
  EXPECT_EQ(sq.lo, 0.0);  // an even power is never below 0, even though x takes negative values
  expect_close(sq.hi, 4);
  const Interval neg = over(GiNaC::pow(x, 2), {-3, -1});
  expect_close(neg.lo, 1), expect_close(neg.hi, 9);
  const Interval cube = over(GiNaC::pow(x, 3), {-2, 1});
  expect_close(cube.lo, -8), expect_close(cube.hi, 1);
  const Interval inv = over(1 / x, {2, 4});
  expect_close(inv.lo, 0.25), expect_close(inv.hi, 0.5);
  const Interval root = over(GiNaC::sqrt(x), {4, 9});
  expect_close(root.lo, 2), expect_close(root.hi, 3);
  // Outward: an exact result is enclosed, not rounded to one side.
  const Interval third = over(GiNaC::numeric(1, 3) + 0 * x, {0, 1});
  EXPECT_LE(third.lo, 1.0 / 3);
  EXPECT_GE(third.hi, 1.0 / 3);
  EXPECT_LT(third.lo, third.hi);
}

TEST(Interval, SineAndCosineReachTheirExtremaExactlyWhereTheRangeCrossesThem) {
  const Interval s = over(GiNaC::sin(x), {0.1, 3});  // crosses π/2
  EXPECT_EQ(s.hi, 1.0);
  expect_close(s.lo, std::sin(0.1));                 // sin 0.1 < sin 3
  const Interval c = over(GiNaC::cos(x), {3, 3.5});  // crosses π
  EXPECT_EQ(c.lo, -1.0);
  expect_close(c.hi, std::cos(3.5));                     // cos 3.5 > cos 3
  const Interval both = over(GiNaC::cos(x), {-0.5, 4});  // crosses 0 and π
  EXPECT_EQ(both.lo, -1.0);
  EXPECT_EQ(both.hi, 1.0);
  const Interval low = over(GiNaC::sin(x), {4, 5});  // crosses 3π/2
  EXPECT_EQ(low.lo, -1.0);
  expect_close(low.hi, std::sin(4));
  const Interval none = over(GiNaC::cos(x), {0.5, 1});  // no extremum: the endpoint values
  expect_close(none.lo, std::cos(1)), expect_close(none.hi, std::cos(0.5));
  EXPECT_GT(none.lo, 0.5);
  // Just past π (the extremum is outside by 1e-6): the minimum is not −1.
  const Interval past = over(GiNaC::cos(x), {M_PI + 1e-6, 4});
  EXPECT_GT(past.lo, -1.0);
  // sin(x + π) = −sin x: π is enclosed.
  const Interval shifted = over(GiNaC::sin(x + GiNaC::Pi), {0.2, 0.4});
  EXPECT_LE(shifted.lo, -std::sin(0.4));
  EXPECT_GE(shifted.hi, -std::sin(0.2));
  EXPECT_LT(shifted.hi - shifted.lo, std::sin(0.4) - std::sin(0.2) + 1e-12);
  const Interval wide = over(GiNaC::sin(x), {-inf, inf});
  EXPECT_EQ(wide.lo, -1.0);
  EXPECT_EQ(wide.hi, 1.0);
}

TEST(Interval, WhatIsUndefinedSomewhereInTheBoxHasNoEnclosure) {
  EXPECT_FALSE(maybe(1 / x, {-1, 1}));  // a pole at 0: no interval hides it
  EXPECT_FALSE(maybe(GiNaC::pow(x, -2), {-1, 1}));
  EXPECT_FALSE(maybe(GiNaC::sqrt(x), {-0.1, 1}));
  EXPECT_FALSE(maybe(GiNaC::log(x), {0, 1}));
  EXPECT_FALSE(maybe(GiNaC::tan(x), {1, 2}));  // across π/2
  EXPECT_TRUE(maybe(GiNaC::tan(x), {-1, 1}));
  EXPECT_THROW(interval_of(1 / x, {{x, {-1, 1}}}), std::invalid_argument);
  EXPECT_THROW(interval_of(x * y, {{x, {0, 1}}}), std::invalid_argument);  // y has no interval
}

TEST(Interval, InfiniteRangesGiveSoundBounds) {
  const Interval e = over(1 + GiNaC::pow(x, 2), {-inf, inf});
  expect_close(e.lo, 1.0);  // positive however large x is
  EXPECT_GT(e.lo, 0.99);
  EXPECT_EQ(e.hi, inf);
  const Interval p = over(x * y, {-inf, inf}, {0, 0});  // 0 × ∞ is 0 where the factor is exactly 0
  EXPECT_LE(p.lo, 0.0);
  EXPECT_GE(p.hi, 0.0);
  EXPECT_GT(p.lo, -1e-300);
  EXPECT_LT(p.hi, 1e-300);
}

TEST(Interval, PeriodicityIsRecognisedOnlyForIntegerMultiplesInsideSinAndCos) {
  const GiNaC::symbol a("a"), b("b");
  EXPECT_TRUE(periodic_in(GiNaC::sin(2 * a + b) * GiNaC::cos(a - b) + b, a));
  EXPECT_TRUE(periodic_in(GiNaC::cos(a - b), b));
  EXPECT_FALSE(periodic_in(GiNaC::sin(a / 2), a));
  EXPECT_FALSE(periodic_in(a * GiNaC::cos(a), a));
  EXPECT_FALSE(periodic_in(GiNaC::tan(a), a));    // conservatively: not sin or cos
  EXPECT_TRUE(periodic_in(GiNaC::pow(b, 2), a));  // does not occur at all
}

}  // namespace
}  // namespace pcdgen
