// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The sin and cos of a model's angles (Model::angles), which the generated stage bodies read as
// given: computed at a sample's state, and rotated from there to each RK4 stage. A stage's angle
// differs from the sample's by δ = (a h) q̇_i, a thousandth of a radian at 1 kHz, so
//   sin(q + δ) = sin q + (sin q (cos δ − 1) + cos q sin δ),
//   cos(q + δ) = cos q + (cos q (cos δ − 1) − sin q sin δ),
// with short series for sin δ and cos δ − 1, costs a few multiplications where sin and cos of the
// stage's angle cost two library calls: at 4 robots those calls were 35 % of a closed-loop sample.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <cmath>

namespace pcdgen {

// The largest |δ| rotated by the series: beyond it, sin and cos of the angle itself.
inline constexpr double rotation_limit = 0.125;

// sin δ and cos δ − 1 for |δ| ≤ rotation_limit: Taylor series to δ⁹ and δ¹⁰. The first term left
// out is below 2.3e-17 |sin δ| and 3e-20 (δ¹¹/11!, δ¹²/12! at |δ| = 1/8), under half an ulp.
inline void small_angle_sincos(double delta, double& sin_delta, double& cos_delta_minus_1) noexcept {
  const double d2 = delta * delta;
  sin_delta = delta + delta * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0 + d2 * (-1.0 / 5040.0 + d2 * (1.0 / 362880.0))));
  cos_delta_minus_1 =
      d2 * (-0.5 + d2 * (1.0 / 24.0 + d2 * (-1.0 / 720.0 + d2 * (1.0 / 40320.0 + d2 * (-1.0 / 3628800.0)))));
}

// sin q and cos q of angle q = q0 + δ, δ = q − q0, from s0 = sin q0 and c0 = cos q0: rotated when
// |δ| ≤ rotation_limit, else (a large step, or a NaN) from q itself.
inline void rotated_sincos(double s0, double c0, double q0, double q, double& s, double& c) noexcept {
  const double delta = q - q0;
  if (std::abs(delta) <= rotation_limit) {
    double sd, cd1;
    small_angle_sincos(delta, sd, cd1);
    s = s0 + (s0 * cd1 + c0 * sd);
    c = c0 + (c0 * cd1 - s0 * sd);
  } else {
    s = std::sin(q);
    c = std::cos(q);
  }
}

// The angles' sin and cos at q.
template <class Model>
void angle_trig(const Vec<Model::n>& q, typename Model::AngleTrig& trig) noexcept {
  for (int k = 0; k < Model::angle_count; ++k) {
    const double x = q(Model::angles[k]);
    trig.sin(k) = std::sin(x);
    trig.cos(k) = std::cos(x);
  }
}

// The angles' sin and cos at q from those at q0 (at_q0): what an RK4 stage at q = q0 + a h k reads.
template <class Model>
void rotated_angle_trig(const typename Model::AngleTrig& at_q0, const Vec<Model::n>& q0, const Vec<Model::n>& q,
                        typename Model::AngleTrig& trig) noexcept {
  for (int k = 0; k < Model::angle_count; ++k) {
    const int i = Model::angles[k];
    rotated_sincos(at_q0.sin(k), at_q0.cos(k), q0(i), q(i), trig.sin(k), trig.cos(k));
  }
}

}  // namespace pcdgen
