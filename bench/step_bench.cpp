// time_: one controller + dynamics step of the generated code against a generic run-time baseline
// (bench/dynamic_baseline.hpp: dynamic-size Eigen, Ds by QR, C and Ṡ by finite differences of the
// numeric M). One step = pcdgen::control_step (PBSC, eq. 25) + one pcdgen::reduced_dynamics at a
// fixed state; the baseline does the same work. Pairs are registered adjacently:
//   BM_GeneratedStep<sys>                   generated code
//   BM_DynamicBaselineStep<sys>             baseline, terms evaluated in control and in dynamics
//                                           (the structure of the generated step)
//   BM_DynamicBaselineStepSharedTerms<sys>  baseline, terms evaluated once (a lower bound on it)
// speedup = baseline time / generated time; with the console output (the default) a table of the
// ratios is printed after the runs. The baseline case aborts (SkipWithError) if its reduced q̈ or
// ur disagrees with the generated runtime's at the benchmark state.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

#include "dynamic_baseline.hpp"
#include "hopping_robot/hopping_robot.hpp"
#include "pcdgen/simulation.hpp"
#include "vertical_coin/vertical_coin.hpp"
#include "wmr_formation4/wmr_formation4.hpp"

namespace {

using pcdgen::Mat;
using pcdgen::Vec;
namespace bl = pcdgen::bench::baseline;

// A fixed, generic state near the spec's initial state: q0 + 0.1 sin(1 + i), v_i = cos(1 + 2i).
// ‖νs‖ > εv and r is away from rσ, so the PBSC supervisor takes its no-switch path (no manifold
// distance, no switch; checked after the run), and the stopping criterion does not fire.
template <class Model>
pcdgen::State<Model> bench_state(const typename Model::Params& P, const typename Model::Gains& G) {
  Vec<Model::n> q0, dq0;
  Model::initial_state(P, G, q0, dq0);
  pcdgen::State<Model> x;
  for (int i = 0; i < Model::n; ++i) x.q(i) = q0(i) + 0.1 * std::sin(1.0 + i);
  for (int i = 0; i < Model::nv; ++i) x.v(i) = std::cos(1.0 + 2.0 * i);
  return x;
}

template <class Model>
struct Controller {
  typename Model::Params P;
  typename Model::Gains G;
  pcdgen::State<Model> x;
  pcdgen::Workspace<Model> w;
  pcdgen::ControllerState<Model> cs;
  pcdgen::SampleRow<Model> row;
  Controller() : x(bench_state<Model>(P, G)) {
    Model::targets(P, G, cs.target_pbvc, cs.target_pbsc);
    cs.pbsc.start(P, G, x.q);
  }
};

template <class Model>
void set_counters(benchmark::State& st) {
  st.counters["n"] = Model::n;
  st.counters["steps/s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

template <class Model>
void BM_GeneratedStep(benchmark::State& st) {
  Controller<Model> c;
  Vec<Model::n> dq;
  Vec<Model::nv> dv;
  unsigned status = pcdgen::status_ok;
  for (auto _ : st) {
    benchmark::DoNotOptimize(c.x);
    status |= pcdgen::control_step<Model>(c.P, c.G, pcdgen::Controller::pbsc, 0.0, c.x, c.w, c.cs, c.row);
    // The first RK4 stage at the state the control step has evaluated, as the simulator runs it.
    status |= pcdgen::reduced_dynamics_evaluated<Model>(c.P, c.x.v, c.row.c.u, dq, dv, c.w);
    benchmark::DoNotOptimize(dq);
    benchmark::DoNotOptimize(dv);
    benchmark::DoNotOptimize(c.row);
  }
  if (status != pcdgen::status_ok) st.SkipWithError(pcdgen::status_text(status));
  if (c.cs.pbsc.stopped || c.cs.pbsc.switches.count) st.SkipWithError("PBSC supervisor left its no-switch path");
  set_counters<Model>(st);
}

template <class Model, bool shared_terms>
void BM_DynamicBaselineStep(benchmark::State& st) {
  Controller<Model> c;
  // The generated control at the state, as the input of the agreement check.
  pcdgen::control_step<Model>(c.P, c.G, pcdgen::Controller::pbsc, 0.0, c.x, c.w, c.cs, c.row);
  const Vec<Model::nr> r_sigma = c.cs.pbsc.r_ref;
  const auto check = bl::check_against_generated<Model>(c.P, c.G, c.x.q, c.x.v, r_sigma, c.row.c.u);
  if (!check.ok) {
    st.SkipWithError(check.message.c_str());
    return;
  }
  const bl::System sys = bl::make_system<Model>(c.P, c.G);
  bl::Workspace ws(sys);
  const Eigen::VectorXd q = c.x.q, r_s = r_sigma;
  const Eigen::VectorXd v = bl::velocity_from_dq(sys, q, Eigen::VectorXd(c.w.dq), ws);
  bl::Output out;
  Eigen::VectorXd dq(sys.n), dv(sys.nv());
  unsigned status = pcdgen::status_ok;
  for (auto _ : st) {
    benchmark::DoNotOptimize(q.data());
    benchmark::DoNotOptimize(v.data());
    status |= shared_terms ? bl::step_shared_terms(sys, q, v, r_s, ws, out, dq, dv)
                           : bl::step(sys, q, v, r_s, ws, out, dq, dv);
    benchmark::DoNotOptimize(dq.data());
    benchmark::DoNotOptimize(dv.data());
    benchmark::DoNotOptimize(out.u.data());
    benchmark::ClobberMemory();
  }
  if (status != pcdgen::status_ok) st.SkipWithError(pcdgen::status_text(status));
  st.counters["check_ddq_err"] = check.ddq_error / check.ddq_scale;
  set_counters<Model>(st);
}

template <class Model>
void register_system(const char* name) {
  const std::string s = std::string("<") + name + ">";
  benchmark::RegisterBenchmark(("BM_GeneratedStep" + s).c_str(), BM_GeneratedStep<Model>);
  benchmark::RegisterBenchmark(("BM_DynamicBaselineStep" + s).c_str(), BM_DynamicBaselineStep<Model, false>);
  benchmark::RegisterBenchmark(("BM_DynamicBaselineStepSharedTerms" + s).c_str(), BM_DynamicBaselineStep<Model, true>);
}

// The console reporter, remembering each case's real time to print the speedups at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  using ConsoleReporter::ConsoleReporter;
  std::map<std::string, double> ns_per_step, median;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const double ns = r.GetAdjustedRealTime() * 1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit);
      const std::string name = r.run_name.function_name;
      if (r.run_type == Run::RT_Iteration && !ns_per_step.count(name)) ns_per_step[name] = ns;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") median[name] = ns;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  double time(const std::string& name) const {
    if (auto it = median.find(name); it != median.end()) return it->second;
    if (auto it = ns_per_step.find(name); it != ns_per_step.end()) return it->second;
    return NAN;
  }
  void print_ratios(const char* const* systems, int count) const {
    std::printf("\nspeedup = baseline / generated (real time per step%s)\n", median.empty() ? "" : ", medians");
    std::printf("%-16s %14s %14s %9s %20s %9s\n", "system", "generated ns", "baseline ns", "speedup",
                "baseline-shared ns", "speedup");
    for (int i = 0; i < count; ++i) {
      const std::string s = std::string("<") + systems[i] + ">";
      const double g = time("BM_GeneratedStep" + s), b = time("BM_DynamicBaselineStep" + s),
                   bs = time("BM_DynamicBaselineStepSharedTerms" + s);
      if (std::isnan(g) && std::isnan(b)) continue;
      std::printf("%-16s %14.1f %14.1f %8.1fx %20.1f %8.1fx\n", systems[i], g, b, b / g, bs, bs / g);
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  bool console = true, tabular = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--benchmark_format=", 19) == 0 && std::strcmp(argv[i] + 19, "console") != 0)
      console = false;
    if (std::strcmp(argv[i], "--benchmark_counters_tabular=true") == 0 ||
        std::strcmp(argv[i], "--benchmark_counters_tabular=1") == 0)
      tabular = true;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  static const char* const systems[] = {"vertical_coin", "hopping_robot", "wmr_formation4"};
  register_system<pcdgen_sys_vertical_coin::Model>(systems[0]);
  register_system<pcdgen_sys_hopping_robot::Model>(systems[1]);
  register_system<pcdgen_sys_wmr_formation4::Model>(systems[2]);
  if (console) {
    int opts = isatty(fileno(stdout)) ? benchmark::ConsoleReporter::OO_Color : benchmark::ConsoleReporter::OO_None;
    if (tabular) opts |= benchmark::ConsoleReporter::OO_Tabular;
    RatioReporter reporter(static_cast<benchmark::ConsoleReporter::OutputOptions>(opts));
    benchmark::RunSpecifiedBenchmarks(&reporter);
    reporter.print_ratios(systems, 3);
  } else {
    benchmark::RunSpecifiedBenchmarks();
  }
  benchmark::Shutdown();
  return 0;
}
