// The rotation of the angles' sin and cos from a sample's state to an RK4 stage's
// (runtime/pcdgen/angles.hpp), against the library's sin and cos in long double at the stage's angle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "pcdgen/angles.hpp"

namespace {

// The error of (s, c) against sin q and cos q in long double (glibc's are within an ulp of the
// exact values, far below the bound tested).
double error_at(double q, double s, double c) {
  const long double x = q;
  return static_cast<double>(std::max(std::fabs(s - std::sin(x)), std::fabs(c - std::cos(x))));
}

std::vector<double> sample_angles() {
  std::vector<double> out{0.0,  1e-300, -1e-9, 0.5,  -1.0,     1.5707963267948966, 3.141592653589793,
                          -2.9, 6.3,    100.0, -1e3, 12345.678};
  for (int k = -40; k <= 40; ++k) out.push_back(0.1234567 * k);
  return out;
}

std::vector<double> sample_increments() {
  std::vector<double> out{0.0, 1e-300, 1e-15, 1e-9, 1e-6, 5e-4, 1e-3, 0.01, 0.05, 0.1, 0.124, pcdgen::rotation_limit};
  const std::size_t positive = out.size();
  for (std::size_t i = 0; i < positive; ++i) out.push_back(-out[i]);
  for (int k = 1; k < 50; ++k) out.push_back(pcdgen::rotation_limit * k / 50.0);
  return out;
}

TEST(RotatedSincos, WithinTwoUlpsOfOneOfTheStageAnglesSinAndCos) {
  double worst = 0;
  for (double q0 : sample_angles())
    for (double delta : sample_increments()) {
      const double q = q0 + delta;  // the stage's angle, rounded as the integrator rounds it
      double s = 0, c = 0;
      pcdgen::rotated_sincos(std::sin(q0), std::cos(q0), q0, q, s, c);
      const double error = error_at(q, s, c);
      worst = std::max(worst, error);
      EXPECT_LE(error, 2 * std::numeric_limits<double>::epsilon()) << "q0 = " << q0 << ", delta = " << delta;
    }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("worst_error", text);
}

TEST(RotatedSincos, NoIncrementGivesTheSampleValuesThemselves) {
  for (double q0 : sample_angles()) {
    double s = 0, c = 0;
    const double s0 = std::sin(q0), c0 = std::cos(q0);
    pcdgen::rotated_sincos(s0, c0, q0, q0, s, c);
    EXPECT_EQ(s, s0);
    EXPECT_EQ(c, c0);
  }
}

// Beyond the limit (a long step or a fast angle) the stage's angle is evaluated itself: the
// library's values exactly, whatever the sample's values were.
TEST(RotatedSincos, BeyondTheLimitTheLibrarysValuesAtTheAngle) {
  for (double q0 : sample_angles())
    for (double delta : {0.126, -0.2, 1.0, 3.0, -40.0}) {
      const double q = q0 + delta;
      double s = 0, c = 0;
      pcdgen::rotated_sincos(0.25, -7.0, q0, q, s, c);  // sample values that are not sin q0, cos q0
      EXPECT_EQ(s, std::sin(q));
      EXPECT_EQ(c, std::cos(q));
    }
}

TEST(RotatedSincos, ANonFiniteAngleGivesNonFiniteValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double q : {nan, inf, -inf}) {
    double s = 0, c = 0;
    pcdgen::rotated_sincos(std::sin(0.3), std::cos(0.3), 0.3, q, s, c);
    EXPECT_FALSE(std::isfinite(s));
    EXPECT_FALSE(std::isfinite(c));
  }
}

// The series themselves, against sin δ and cos δ − 1 in long double: relative errors within an
// ulp over the whole range they are used on.
TEST(SmallAngleSincos, WithinAnUlpOfSinAndCosMinusOne) {
  for (int k = -1000; k <= 1000; ++k) {
    const double delta = pcdgen::rotation_limit * k / 1000.0;
    if (delta == 0) continue;
    double sd = 0, cd1 = 0;
    pcdgen::small_angle_sincos(delta, sd, cd1);
    const long double x = delta;
    const long double sin_x = std::sin(x), cos_x_minus_1 = -2 * std::sin(x / 2) * std::sin(x / 2);
    EXPECT_LE(std::fabs((sd - sin_x) / sin_x), 1.5 * std::numeric_limits<double>::epsilon()) << delta;
    EXPECT_LE(std::fabs((cd1 - cos_x_minus_1) / cos_x_minus_1), 2.5 * std::numeric_limits<double>::epsilon()) << delta;
  }
}

}  // namespace
