// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The effects of a real robot (Sec. V-D) for emulated experiments: the plant's parameters differ
// from the controller's nominal ones, poses are measured with noise and quantisation at the
// control rate, velocities come from numerically differentiated (and low-pass filtered) poses,
// inputs saturate, and actuators have Coulomb friction. Allocation-free.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <limits>
#include <random>
#include <string>
#include <vector>

#include "pcdgen/dynamics.hpp"
#include "pcdgen/integrator.hpp"  // rk4
#include "pcdgen/settings.hpp"    // RealismSettings
#include "pcdgen/velocity_estimator.hpp"

namespace pcdgen {

inline double quantize(double x, double step) { return step > 0 ? step * std::round(x / step) : x; }

// Friction opposes the actuator's own velocity Bᵀq̇ (its power conjugate: uᵀBᵀq̇ = τᵀq̇); a tanh
// with a 1e-3 rad/s knee keeps the right-hand side smooth for RK4.
template <class Model>
unsigned plant_dynamics(const typename Model::Params& plant, const RealismSettings& r, const Vec<Model::n>& q,
                        const Vec<Model::nv>& v, const Vec<Model::ni>& u, Vec<Model::n>& dq, Vec<Model::nv>& dv,
                        Workspace<Model>& w) noexcept {
  if (r.coulomb <= 0) return reduced_dynamics<Model>(plant, q, v, u, dq, dv, w);
  Model::kinematics(plant, q, w.kin);
  Vec<Model::n> qdot;
  pattern_times(w.kin.S, v, qdot);
  Model::actuation(plant, q, w.B, w.tau0);
  Vec<Model::ni> omega;
  pattern_transpose_times(w.B, qdot, omega);
  Vec<Model::ni> u_eff = u;
  for (int i = 0; i < Model::ni; ++i) u_eff(i) -= r.coulomb * std::tanh(omega(i) / 1e-3);
  return reduced_dynamics<Model>(plant, q, v, u_eff, dq, dv, w);
}

template <class Model>
unsigned plant_rk4_step(const typename Model::Params& plant, const RealismSettings& r, Vec<Model::n>& q,
                        Vec<Model::nv>& v, const Vec<Model::ni>& u, double h, Workspace<Model>& w) noexcept {
  return rk4<Model>(q, v, h,
                    [&](int, const Vec<Model::n>& qk, const Vec<Model::nv>& vk, Vec<Model::n>& dq,
                        Vec<Model::nv>& dv) noexcept { return plant_dynamics<Model>(plant, r, qk, vk, u, dq, dv, w); });
}

// Pose measurement and velocity estimation at the control rate.
template <class Model>
struct Sensor {
  RealismSettings settings;
  std::mt19937 rng;
  std::normal_distribution<double> gauss{0.0, 1.0};
  VelocityEstimator<Model> estimator;

  explicit Sensor(const RealismSettings& s) : settings(s), rng(s.seed * 7919u + 17u) {}

  Vec<Model::n> measure(const Vec<Model::n>& q) noexcept {
    Vec<Model::n> m;
    for (int i = 0; i < Model::n; ++i) {
      const bool shape = i >= Model::ns;
      const double sigma = shape ? settings.noise_r : settings.noise_s;
      m(i) = quantize(q(i) + sigma * gauss(rng), shape ? settings.quantum_r : settings.quantum_s);
    }
    return m;
  }

  // Backward difference of measured poses (angles unwrapped), then a first-order low-pass.
  const Vec<Model::n>& differentiate(const Vec<Model::n>& measured, double period) noexcept {
    return estimator.update(measured, period, settings.velocity_filter_hz);
  }
};

// The plant's parameters: each nominal value scaled by 1 + U(−spread, spread), except those the
// spec marks `spread: false` (Model::parameter_spread). A draw is made for every parameter, kept
// or not, so excluding one leaves the others' draws as they were.
template <class Model>
typename Model::Params perturbed_parameters(const typename Model::Params& nominal, double spread, unsigned seed) {
  typename Model::Params plant = nominal;
  std::mt19937 rng(seed * 104729u + 3u);
  std::uniform_real_distribution<double> u(-spread, spread);
  for (int i = 0; i < Model::parameter_count; ++i) {
    const double factor = 1.0 + u(rng);
    if (Model::parameter_spread[static_cast<std::size_t>(i)]) Model::parameter(plant, i) *= factor;
  }
  return plant;
}

// The names of the parameters a spread perturbs (none when it is 0), for the summaries.
template <class Model>
std::vector<std::string> spread_parameter_names(double spread) {
  std::vector<std::string> names;
  if (spread > 0)
    for (int i = 0; i < Model::parameter_count; ++i)
      if (Model::parameter_spread[static_cast<std::size_t>(i)]) names.emplace_back(Model::parameter_names[i]);
  return names;
}

// The plant's inertial-parameter error of a robustness study (Sec. IV-D): each uncertain parameter
// (Model::uncertain_parameters) becomes nominal·(1 + σk·error), σk = ±1 drawn from the seed, so every
// one is off by exactly that fraction. The controller keeps the nominal values.
template <class Model>
void apply_inertia_error(typename Model::Params& plant, double error, unsigned seed) {
  std::mt19937 rng(seed * 15485863u + 5u);
  std::bernoulli_distribution up(0.5);
  for (int k = 0; k < Model::uncertain_count; ++k)
    Model::parameter(plant, Model::uncertain_parameters[k]) *= 1.0 + (up(rng) ? error : -error);
}

}  // namespace pcdgen
