// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The Python extension of a generated system whose spec has a plant block: python_binding.hpp's
// module, whose simulate(plant="mujoco") runs the closed loop against MuJoCo as
// `pcdgen simulate --plant mujoco` does (mujoco_simulation.hpp, the same summary with the plant's
// slip and friction-cone figures). pcdgen.compile() builds it, linked with -lmujoco, from
// templates/python_mujoco_module.cpp.mustache when `pcdgen generate --mujoco-plant` wrote the
// block's header (<system>/<system>_mujoco_plant.hpp). The MJCF is found, and checked, relative to
// the spec compile() was given, when a run uses it: a missing MJCF fails that run, not the compile.
#include "pcdgen/mujoco_simulator_main.hpp"  // first: MuJoCo, then the runtime, which configures Eigen

#include <memory>
#include <string>

#include "pcdgen/mjcf_path.hpp"
#include "pcdgen/python_binding.hpp"

namespace pcdgen {

namespace python_detail {

// "spec:line:column: error: ", as the command line's SpecError locates a message.
inline std::string located(const std::string& file, int line, int column) {
  std::string out = file.empty() ? std::string("<spec>") : file;
  if (line > 0) out += ":" + std::to_string(line);
  if (line > 0 && column > 0) out += ":" + std::to_string(column);
  return out + ": error: ";
}

template <class Model>
py::dict mujoco_run(const MujocoPlantSpec& block, const typename Model::Params& P, const typename Model::Gains& G,
                    const Vec<Model::n>& q0, const Vec<Model::n>& dq0, const SimulatorCommand& c,
                    const std::string& spec_file, long rows) {
  MujocoPlantSpec spec = block;
  spec.spec_file = spec_file;
  std::string problem;
  spec.mjcf = resolve_mjcf_path(spec_file, block.mjcf, problem);
  if (!problem.empty()) throw py::value_error(located(spec_file, block.mjcf_line, block.mjcf_column) + problem);
  if (c.friction > 0) spec.friction = c.friction;
  const auto plant = std::make_unique<MujocoPlant<Model>>();
  if (problem = plant->load(spec); !problem.empty()) throw py::value_error(problem);
  const RecordingLogger<Model> log(rows);
  MujocoSummary r;
  {
    py::gil_scoped_release release;  // the run touches no Python object
    r = mujoco_simulate<Model>(P, G, q0, dq0, c.settings, *plant, log);
  }
  if (!r.error.empty()) throw py::value_error(r.error);
  if (log.overflowed()) throw std::logic_error("pcdgen: more samples than mujoco_simulate's loop count");
  py::dict out = log.columns();
  const py::object loads = py::module_::import("json").attr("loads");
  out["summary"] = loads(mujoco_summary_json<Model>(r, *plant, c.settings, c.controller).dump());
  return out;
}

}  // namespace python_detail

// bind_system, with simulate(plant="mujoco") on the spec's plant block.
template <class Model>
void bind_mujoco_system(py::module_& m, const MujocoPlantSpec& block) {
  PythonSystem<Model>::mujoco_run = [block](const typename Model::Params& P, const typename Model::Gains& G,
                                            const Vec<Model::n>& q0, const Vec<Model::n>& dq0,
                                            const SimulatorCommand& c, const std::string& spec_file, long rows) {
    return python_detail::mujoco_run<Model>(block, P, G, q0, dq0, c, spec_file, rows);
  };
  bind_system<Model>(m);
}

}  // namespace pcdgen
