// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The closed-loop simulator of a generated system as a program: the generated simulate_main.cpp
// is `return pcdgen::simulator_main<Model>(argc, argv);` (with the spec's obstacle tables as a
// third argument where it has control.obstacles). One run writes the CSV (one row per
// control sample) and the summary JSON; --monte-carlo N writes the study's JSON instead.
// Exit status: 0 done, 1 an output cannot be written or the initial state is inadmissible,
// 2 usage, 4 the run stopped on a fault (docs/cli.md).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "pcdgen/monte_carlo.hpp"
#include "pcdgen/simulation.hpp"
#include "pcdgen/simulation_json.hpp"
#include "pcdgen/simulator_options.hpp"

namespace pcdgen {

// The fault that stopped the run, on standard error: what, when, and the state.
inline void report_fault(const SimulationSummary& s) {
  std::fprintf(stderr, "simulate: stopped at t = %.6f s: %s", s.fault_time, status_text(s.fault));
  if (fault_has_value(s.fault)) std::fprintf(stderr, " (%.6g > %.6g)", s.fault_value, s.fault_limit);
  std::fprintf(stderr, "\n  q = %s\n  v = %s\n", Json(s.fault_q).dump().c_str(), Json(s.fault_v).dump().c_str());
}

// The JSON to `path`, or to standard output when path is empty; false when it cannot be written.
inline bool write_json(const Json& j, const std::string& path) {
  const std::string text = j.dump(2) + "\n";
  if (path.empty()) return std::fputs(text.c_str(), stdout) >= 0;
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) std::fprintf(stderr, "simulate: error: cannot write %s: %s\n", path.c_str(), std::strerror(errno));
  return static_cast<bool>(out);
}

// x.v = [νs; ṙ] with S(x.q) v = q̇0; false for a q̇0 outside D(x.q), which violates the constraint.
template <class Model>
bool admissible_velocity(const typename Model::Params& P, const Vec<Model::n>& dq0, State<Model>& x) {
  const auto k = std::make_unique<typename Model::Kinematics>();  // large systems: not on the stack
  x.v = shape_velocity<Model>(P, x.q, dq0, *k);
  Vec<Model::n> dq;
  pattern_times(k->S, x.v, dq);
  return (dq - dq0).norm() <= 1e-9 * (1.0 + dq0.norm());
}

// The spec's initial state (q0, q̇0) as x = (q0, v); false when q̇0 violates the constraint.
template <class Model>
bool initial_state(const typename Model::Params& P, const typename Model::Gains& G, State<Model>& x) {
  Vec<Model::n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  return admissible_velocity<Model>(P, dq0, x);
}

// `obstacles`: the spec's obstacles, whose clearance a Monte Carlo run must keep positive (the
// generated main passes its tables; none without control.obstacles).
template <class Model>
int simulator_main(int argc, char** argv, const ClearanceGeometry* obstacles = nullptr) {
  SimulatorCommand c = default_simulator_command<Model>();
  const std::string error = parse_simulator_command_for<Model>(argc, argv, c);
  if (!error.empty()) {
    std::fprintf(stderr, "simulate: error: %s\n", error.c_str());
    return 2;
  }
  SimulationSettings& settings = c.settings;
  const bool tty = !c.quiet && isatty(STDERR_FILENO);
  settings.progress = tty;

  const typename Model::Params P;
  typename Model::Gains G;
  Model::controller_gains(G, gain_set(settings.controller));
  if (const std::string gain_error = apply_gains<Model>(c, G); !gain_error.empty()) {
    std::fprintf(stderr, "simulate: error: %s\n", gain_error.c_str());
    return 2;
  }
  State<Model> x;
  if (!initial_state<Model>(P, G, x)) {
    std::fprintf(stderr, "simulate: error: the initial velocity violates the constraint (it is not in D(q0))\n");
    return 1;
  }
  if (c.monte_carlo.runs > 0) {
    // Runs 1..N: each draws its initial configuration around q0 and, with realism on, the plant's
    // parameters and the measurement noise (runtime/pcdgen/monte_carlo.hpp).
    c.monte_carlo.obstacles = obstacles;
    std::vector<MonteCarloRun> runs;
    for (int k = 0; k < c.monte_carlo.runs; ++k) {
      const unsigned seed = static_cast<unsigned>(c.first_seed) + static_cast<unsigned>(k);
      runs.push_back(monte_carlo_run<Model>(P, G, x.q, settings, c.monte_carlo, seed));
      if (tty) std::fprintf(stderr, "\r  monte carlo: %d / %d", k + 1, c.monte_carlo.runs);
    }
    if (tty) std::fputc('\n', stderr);
    return write_json(monte_carlo_json<Model>(runs, settings, c.monte_carlo, c.controller), c.json_path) ? 0 : 1;
  }
  std::FILE* csv = c.csv_path.empty() ? nullptr : std::fopen(c.csv_path.c_str(), "w");
  if (!c.csv_path.empty() && !csv) {
    std::fprintf(stderr, "simulate: error: cannot write %s: %s\n", c.csv_path.c_str(), std::strerror(errno));
    return 1;
  }
  const CsvLogger<Model> log(csv, tty ? stderr : nullptr);
  const SimulationSummary summary = simulate<Model>(P, G, x, settings, log);
  if (csv && std::fclose(csv) != 0) {
    std::fprintf(stderr, "simulate: error: cannot write %s: %s\n", c.csv_path.c_str(), std::strerror(errno));
    return 1;
  }
  if (!write_json(summary_json<Model>(summary, settings, c.controller), c.json_path)) return 1;
  if (summary.fault != status_ok) report_fault(summary);
  return summary.status == status_ok ? 0 : 4;
}

}  // namespace pcdgen
