#pragma once
// A ring formation of N differential-drive robots as spec text (Sec. V-C), for scaling benchmarks.
#include <string>

namespace pcdgen::bench {

// `controllers`: also the gains, PBVC profile and PBSC switching set that `pcdgen generate` needs
// (the PBSC's separation D given, so no optimiser runs).
inline std::string formation_spec(int agents, bool controllers = false) {
  std::string m, I, d, offsets;
  for (int k = 0; k < agents; ++k) {
    const char* sep = k ? ", " : "";
    m += sep + std::to_string(1.0 + 0.01 * k);
    I += sep + std::to_string(0.1 + 0.001 * k);
    d += sep + std::to_string(0.1 + 0.002 * k);
    offsets += std::string(sep) + "[" + std::to_string(k) + ", 0]";
  }
  const std::string control =
      controllers
          ? "  gains: {ks: 5, bs: 5, kp: 5, kd: 2.45, w: 3}\n"
            "  pbvc: {profile: {theta: w*t}, stop: {kappa: 1e-3, phi: 0.02}}\n"
            "  pbsc: {switching: [{theta: pi/4}, {theta: 3*pi/4}], separation: 0.1, stop: {kappa: 1e-3, phi: 0.02}}\n"
          : "  gains: {ks: 200}\n";
  return "system: formation" + std::to_string(agents) +
         "\nparameters: {m: 1, Ic: 0.1, d: 0.1, c: 0.1, rw: 0.0325}\n"
         "agents: {count: " +
         std::to_string(agents) + ", parameters: {m: [" + m + "], Ic: [" + I + "], d: [" + d +
         "]}}\n"
         "coordinates: {s: [x, y], r: [theta]}\n"
         "kinetic_energy: m/2*(dx^2 + dy^2) + m*d*dtheta*(cos(theta)*dy - sin(theta)*dx) + (Ic + m*d^2)/2*dtheta^2\n"
         "constraints: [sin(theta)*dx - cos(theta)*dy]\n"
         "actuation:\n  inputs: [u_right, u_left]\n  tau: {x: cos(theta)*(u_right + u_left)/rw, "
         "y: sin(theta)*(u_right + u_left)/rw, theta: c*(u_right - u_left)/rw}\n"
         "control:\n  target: {theta: 0}\n" +
         control + "  potential: {formation: {graph: ring, gain: ks, position: [x, y], offsets: [" + offsets + "]}}\n" +
         (controllers
              ? "traction:\n  mu: 0.8\n  contacts:\n    right: {normal: m*9.81/2, force: [u_right/rw, lambda1/2]}\n"
                "    left: {normal: m*9.81/2, force: [u_left/rw, lambda1/2]}\n"
              : "");
}

}  // namespace pcdgen::bench
