// Host side of `make embedded` (docs/embedded.md): runs the system's closed loop on the host
// (simulate(): RK4 plant, the spec's actuators), keeps the measured (t, q, q̇) of every control
// sample, feeds them to pcdgen::ControlLoop exactly as a robot would, and writes the states with
// the host's commands u to a trace file. The cross-compiled targets replay the same states through
// the same ControlLoop and must reproduce every u.
//
// The commands come from ControlLoop, not from the simulation's own controller, so the comparison
// is of one code path on two machines: the targets see nothing the host did not.
//
// Built once per system: -DPCDGEN_EMBEDDED_HEADER="<dir>/<name>.hpp" -DPCDGEN_EMBEDDED_NS=<ns>.
//   record_trace pbvc|pbsc OUT.trace [T_FINAL]   (T_FINAL: the spec's simulation.t_final)
#include <pcdgen/controller.hpp>
#include <pcdgen/simulation.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include PCDGEN_EMBEDDED_HEADER
#include "trace_format.hpp"

namespace {

using Model = PCDGEN_EMBEDDED_NS::Model;
using pcdgen_embedded::TraceController;

struct Sample {
  double t;
  pcdgen::Vec<Model::n> q, qdot;
};

// simulate()'s logger: the true state of each sample, q̇ = S(q) v as an encoder would measure it.
struct Recorder {
  std::vector<Sample>* samples;
  void header() const {}
  template <class Row>
  void row(const Row& r) const {
    samples->push_back({r.t, r.q, r.dq});
  }
};

int fail(const std::string& message) {
  std::fprintf(stderr, "record_trace: error: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) return fail("usage: record_trace pbvc|pbsc OUT.trace [T_FINAL]");
  const std::string which = argv[1];
  if (which != "pbvc" && which != "pbsc") return fail("controller must be pbvc or pbsc, not " + which);
  const pcdgen::Controller controller = which == "pbvc" ? pcdgen::Controller::pbvc : pcdgen::Controller::pbsc;
  double t_final = Model::default_t_final;
  if (argc == 4) {
    char* end = nullptr;
    t_final = std::strtod(argv[3], &end);
    if (end == argv[3] || *end != '\0' || !(t_final > 0)) return fail(std::string("bad T_FINAL ") + argv[3]);
  }

  const Model::Params P;
  Model::Gains G;
  Model::controller_gains(G, pcdgen::gain_set(controller));
  pcdgen::State<Model> x;
  pcdgen::Vec<Model::n> qdot0;
  Model::initial_state(P, G, x.q, qdot0);
  auto kinematics = std::make_unique<Model::Kinematics>();
  x.v = pcdgen::shape_velocity<Model>(P, x.q, qdot0, *kinematics);

  pcdgen::SimulationSettings settings;
  settings.controller = controller;
  settings.t_final = t_final;
  settings.dt = Model::default_dt;
  settings.pbsc = G.pbsc_thresholds;
  std::vector<Sample> samples;
  const pcdgen::SimulationSummary summary = pcdgen::simulate<Model>(P, G, x, settings, Recorder{&samples});
  if (summary.status != pcdgen::status_ok)
    return fail("the host's closed loop raised " + std::string(pcdgen::status_text(summary.status)));
  if (samples.size() < 2) return fail("the closed loop logged fewer than two samples");

  // The controller as the targets run it: the default configuration with the chosen controller.
  auto loop = std::make_unique<pcdgen::ControlLoop<Model>>();
  pcdgen::ControlLoop<Model>::Config config;
  config.controller = controller;
  config.period = settings.dt;
  loop->configure(config);
  if (const unsigned st = loop->activate(samples[0].t, samples[0].q, samples[0].qdot); st != pcdgen::control_ok)
    return fail(std::string("activate refused: ") + pcdgen::control_status_text(st));

  pcdgen_embedded::TraceHeader h;
  h.n = Model::n;
  h.ni = Model::ni;
  h.samples = static_cast<std::uint32_t>(samples.size());
  h.controller = static_cast<std::uint32_t>(which == "pbvc" ? TraceController::pbvc : TraceController::pbsc);
  h.period = config.period;
  std::FILE* out = std::fopen(argv[2], "wb");
  if (!out) return fail(std::string("cannot write ") + argv[2]);
  bool ok = std::fwrite(&h, sizeof h, 1, out) == 1;
  std::vector<double> record(pcdgen_embedded::record_doubles(Model::n, Model::ni));
  long refused = 0;
  for (const Sample& s : samples) {
    pcdgen::Vec<Model::ni> u;
    const unsigned st = loop->update(s.t, s.q, s.qdot, u);
    refused += (st & pcdgen::control_refused) != 0;
    std::size_t k = 0;
    record[k++] = s.t;
    for (int i = 0; i < Model::n; ++i) record[k++] = s.q(i);
    for (int i = 0; i < Model::n; ++i) record[k++] = s.qdot(i);
    for (int i = 0; i < Model::ni; ++i) record[k++] = u(i);
    record[k++] = static_cast<double>(st);
    ok = ok && std::fwrite(record.data(), sizeof(double), record.size(), out) == record.size();
  }
  ok = std::fclose(out) == 0 && ok;
  if (!ok) return fail(std::string("cannot write ") + argv[2]);
  // A trace whose every command was refused would compare zeros with zeros.
  if (refused > 0) return fail(std::to_string(refused) + " of the host's updates were refused");
  std::printf("record_trace: %s %s: %zu samples, t = %g .. %g s, stop at %g s\n", Model::name, which.c_str(),
              samples.size(), samples.front().t, samples.back().t, summary.t_stop);
  return 0;
}
