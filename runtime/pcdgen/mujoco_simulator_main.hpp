// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The simulator program with a MuJoCo plant (`pcdgen simulate --plant mujoco`): the generated
// main holds the spec's plant block and calls mujoco_simulator_main<Model>(argc, argv, plant).
// Besides the built-in simulator's options it takes --mjcf FILE (the resolved MJCF), --spec-file
// FILE (for located messages) and --friction MU (every geom with friction; overrides the spec's).
// Monte Carlo studies and realism are the built-in plant's only. Exit status as simulator_main's,
// and 5 when the MJCF cannot be loaded or lacks what the plant block maps (the message, located in
// the spec, is on standard error): bad input, which `pcdgen simulate` reports as its exit 1.
#include "pcdgen/mujoco_simulation.hpp"  // first: MuJoCo, then the runtime

#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "pcdgen/simulator_main.hpp"

namespace pcdgen {

inline const char* mujoco_solver_name(int s) { return s == mjSOL_PGS ? "PGS" : s == mjSOL_CG ? "CG" : "Newton"; }
inline const char* mujoco_cone_name(int c) { return c == mjCONE_ELLIPTIC ? "elliptic" : "pyramidal"; }

template <class Model>
Json mujoco_summary_json(const MujocoSummary& r, const MujocoPlant<Model>& plant, const SimulationSettings& settings,
                         const std::string& controller) {
  Json out = summary_json<Model>(r.run, settings, controller);
  const mjModel* m = plant.model();
  const MujocoPlantSpec& s = plant.spec();
  Json geoms = Json::array();
  for (const std::string& g : s.slip_geoms) geoms.push_back(g);
  double friction = 0;  // the largest sliding friction of the model's geoms, as MuJoCo's contacts mix them (max)
  for (int g = 0; g < m->ngeom; ++g) friction = std::max(friction, m->geom_friction[3 * g]);
  out["plant"] = {{"kind", "mujoco"},
                  {"mujoco_version", mj_versionString()},
                  {"mjcf", s.mjcf},
                  {"timestep", m->opt.timestep},
                  {"substeps", r.substeps},
                  {"integrator", m->opt.integrator == mjINT_RK4     ? "RK4"
                                 : m->opt.integrator == mjINT_EULER ? "Euler"
                                                                    : "implicit"},
                  {"solver", mujoco_solver_name(m->opt.solver)},
                  {"cone", mujoco_cone_name(m->opt.cone)},
                  {"impratio", m->opt.impratio},
                  {"iterations", m->opt.iterations},
                  {"tolerance", m->opt.tolerance},
                  {"friction", friction},
                  {"settle_time", r.settle_time}};
  // The measured state's ‖As ṡ‖ (not normalised): zero only if MuJoCo's contacts roll without slip.
  out["max_constraint_residual"] = r.run.max_constraint_residual;
  out["slip"] = {{"geoms", geoms},
                 {"threshold", s.slip_threshold},
                 {"peak", r.slip_peak},
                 {"samples", r.slip_samples},
                 {"fraction", r.slip_fraction},
                 {"no_contact_samples", r.no_contact_samples}};
  out["mujoco_unstable"] = r.unstable;
  out["friction_cone"] = {{"peak_ratio", r.traction_peak},
                          {"samples_at_cone", r.traction_samples},
                          {"fraction_at_cone", static_cast<double>(r.traction_samples) / std::max(1, r.run.samples)}};
  return out;
}

template <class Model>
int mujoco_simulator_main(int argc, char** argv, MujocoPlantSpec plant_spec) {
  // The plant's own options first; the rest (--friction among them) are the simulator's table's.
  std::vector<const char*> rest = {argc > 0 ? argv[0] : "simulate"};
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--mjcf" || a == "--spec-file") {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "simulate: error: %s needs a value\n", argv[i]);
        return 2;
      }
      (a == "--mjcf" ? plant_spec.mjcf : plant_spec.spec_file) = argv[++i];
    } else {
      rest.push_back(argv[i]);
    }
  }
  SimulatorCommand c = default_simulator_command<Model>();
  c.plant = "mujoco";
  std::string error = parse_simulator_command_for<Model>(static_cast<int>(rest.size()), rest.data(), c);
  if (error.empty() && c.plant != "mujoco") error = "this simulator runs the MuJoCo plant only";
  if (error.empty() && plant_spec.mjcf.empty()) error = "--mjcf FILE is required";
  if (!error.empty()) {
    std::fprintf(stderr, "simulate: error: %s\n", error.c_str());
    return 2;
  }
  if (c.friction > 0) plant_spec.friction = c.friction;
  const auto plant = std::make_unique<MujocoPlant<Model>>();
  if (const std::string problem = plant->load(plant_spec); !problem.empty()) {
    std::fprintf(stderr, "%s\n", problem.c_str());
    return 5;
  }
  const typename Model::Params P;
  typename Model::Gains G;
  Model::controller_gains(G, gain_set(c.settings.controller));
  if (const std::string gain_error = apply_gains<Model>(c, G); !gain_error.empty()) {
    std::fprintf(stderr, "simulate: error: %s\n", gain_error.c_str());
    return 2;
  }
  Vec<Model::n> q0, dq0;
  Model::initial_state(P, G, q0, dq0);
  std::FILE* csv = c.csv_path.empty() ? nullptr : std::fopen(c.csv_path.c_str(), "w");
  if (!c.csv_path.empty() && !csv) {
    std::fprintf(stderr, "simulate: error: cannot write %s: %s\n", c.csv_path.c_str(), std::strerror(errno));
    return 1;
  }
  const CsvLogger<Model> log(csv);
  const MujocoSummary r = mujoco_simulate<Model>(P, G, q0, dq0, c.settings, *plant, log);
  if (csv && std::fclose(csv) != 0) {
    std::fprintf(stderr, "simulate: error: cannot write %s: %s\n", c.csv_path.c_str(), std::strerror(errno));
    return 1;
  }
  if (!r.error.empty()) {
    std::fprintf(stderr, "simulate: error: %s\n", r.error.c_str());
    return 1;
  }
  if (!write_json(mujoco_summary_json<Model>(r, *plant, c.settings, c.controller), c.json_path)) return 1;
  if (r.unstable)
    std::fprintf(stderr,
                 "simulate: stopped at t = %.6f s: MuJoCo's acceleration became unstable (it resets its state)\n",
                 r.run.fault_time);
  else if (r.run.fault != status_ok)
    report_fault(r.run);
  return r.run.status == status_ok ? 0 : 4;
}

}  // namespace pcdgen
