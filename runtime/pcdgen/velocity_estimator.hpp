// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// Velocities of a robot that measures only poses: the backward difference of successive poses
// (angles unwrapped, so a heading that crosses ±π does not read as a spin) through a first-order
// low-pass. The emulated experiment's sensor (realism.hpp) and a deployed controller's pose-only
// update (controller.hpp) use this one filter. Allocation-free.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <cmath>

namespace pcdgen {

template <class Model>
struct VelocityEstimator {
  Vec<Model::n> previous, velocity;
  bool primed = false;

  void reset() noexcept { primed = false; }

  // The estimate after a pose measured dt seconds after the previous one; zero at the first. A
  // cutoff of 0 is no filter (the raw difference).
  const Vec<Model::n>& update(const Vec<Model::n>& measured, double dt, double cutoff_hz) noexcept {
    if (!primed) {
      previous = measured;
      velocity.setZero();
      primed = true;
      return velocity;
    }
    Vec<Model::n> raw;
    for (int i = 0; i < Model::n; ++i) {
      const bool angle = i >= Model::ns && Model::r_is_angle[i - Model::ns];
      const double delta = angle ? wrapped_difference(measured(i), previous(i)) : measured(i) - previous(i);
      raw(i) = delta / dt;
    }
    previous = measured;
    const double a = cutoff_hz > 0 ? 1.0 - std::exp(-two_pi * cutoff_hz * dt) : 1.0;
    velocity += a * (raw - velocity);
    return velocity;
  }
};

}  // namespace pcdgen
