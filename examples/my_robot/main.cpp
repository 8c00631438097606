// Stabilise the robot from its spec's initial state with the time-varying controller (PBVC,
// Th. 2) and report how it ended. Exit code 0 when the stopping criterion fired.
#include <cstdio>
#include <pcdgen/simulation.hpp>

#include "my_robot/my_robot.hpp"

using Model = pcdgen_sys_my_robot::Model;

int main() {
  const Model::Params P;
  const Model::Gains G;
  pcdgen::State<Model> x;
  pcdgen::Vec<Model::n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  x.v.setZero();
  pcdgen::SimulationSettings settings;
  settings.t_final = Model::default_t_final;
  settings.dt = Model::default_dt;
  const pcdgen::CsvLogger<Model> no_log(nullptr);
  const pcdgen::SimulationSummary s = pcdgen::simulate<Model>(P, G, x, settings, no_log);
  std::printf("%s: converged=%d t_stop=%.3f phi_s=%.3g error=%.3g\n", Model::name, s.converged, s.t_stop, s.phi_s_final,
              s.error_final);
  return s.converged ? 0 : 1;
}
