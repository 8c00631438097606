// time_: the generated code of a ring formation of N differential-drive robots (the spec of
// bench/formation_spec.hpp, generated at build time for N = 4, 16, 64, 256) against the hand-written
// closed form of the same robots (issue 13's reference), in the same run:
//   BM_HandWritten<N>          ν̇ = (F + m d ω²)/m, ω̇ = (T − m d ν ω)/(I + m d²),
//                              q̇ = (ν cos θ, ν sin θ, ω): one sin and one cos per robot
//   BM_GeneratedReduced<N>     pcdgen::reduced_dynamics_projected (us, ur given), the same map
//   BM_ClosedLoopSample<N>     one PBSC control step and one RK4 step, as `simulate` runs them
// Each case first checks that the generated q̇, v̇ agree with the closed form at the benchmark
// state (SkipWithError otherwise), so the two compute the same thing. Counters: ns per robot.
// The runtime's buffers are on the heap (at N = 256 they take tens of megabytes), as simulate()
// keeps them.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "pcdgen/simulation.hpp"

#include "formation16/formation16.hpp"
#include "formation256/formation256.hpp"
#include "formation4/formation4.hpp"
#include "formation64/formation64.hpp"

namespace {

using pcdgen::Vec;

// The closed form, with the robots' parameters in arrays as hand-written code would keep them.
// Coordinates as pcdgen stacks them: q = (x1, y1, …, xN, yN, θ1 … θN), v = (ν1 … νN, ω1 … ωN).
template <int N>
struct HandWritten {
  std::array<double, N> m{}, inertia{}, d{};
  void dynamics(const Vec<3 * N>& q, const Vec<2 * N>& v, const Vec<N>& F, const Vec<N>& T, Vec<3 * N>& dq,
                Vec<2 * N>& dv) const noexcept {
    for (int k = 0; k < N; ++k) {
      const double th = q(2 * N + k), nu = v(k), om = v(N + k);
      dq(2 * k) = nu * std::cos(th);
      dq(2 * k + 1) = nu * std::sin(th);
      dq(2 * N + k) = om;
      dv(k) = (F(k) + m[k] * d[k] * om * om) / m[k];
      dv(N + k) = (T(k) - m[k] * d[k] * nu * om) / (inertia[k] + m[k] * d[k] * d[k]);
    }
  }
};

template <class Model, int N>
HandWritten<N> hand_written(typename Model::Params& P) {
  HandWritten<N> h;
  for (int k = 0; k < N; ++k) {
    const std::string i = std::to_string(k + 1);
    h.m[k] = Model::parameter(P, Model::parameter_index("m" + i));
    h.inertia[k] = Model::parameter(P, Model::parameter_index("Ic" + i));
    h.d[k] = Model::parameter(P, Model::parameter_index("d" + i));
  }
  return h;
}

// A generic state: q0 + 0.1 sin(1 + i), v_i = cos(1 + 2i), inputs sin(3 + i).
template <class Model>
struct Bench {
  typename Model::Params P;
  typename Model::Gains G;
  pcdgen::State<Model> x;
  Vec<Model::nu> us;
  Vec<Model::nr> ur;
  Bench() {
    Vec<Model::n> q0, dq0;
    Model::initial_state(P, G, q0, dq0);
    for (int i = 0; i < Model::n; ++i) x.q(i) = q0(i) + 0.1 * std::sin(1.0 + i);
    for (int i = 0; i < Model::nv; ++i) x.v(i) = std::cos(1.0 + 2.0 * i);
    for (int i = 0; i < Model::nu; ++i) us(i) = std::sin(3.0 + i);
    for (int i = 0; i < Model::nr; ++i) ur(i) = std::sin(3.0 + Model::nu + i);
  }
};

template <class Model, int N>
bool agrees(benchmark::State& st) {
  static_assert(Model::n == 3 * N && Model::nu == N && Model::nr == N, "one ν and one θ per robot");
  Bench<Model> b;
  const auto w = std::make_unique<pcdgen::Workspace<Model>>();
  Vec<Model::n> dq, dq_hand;
  Vec<Model::nv> dv, dv_hand;
  pcdgen::reduced_dynamics_projected<Model>(b.P, b.x.q, b.x.v, b.us, b.ur, dq, dv, *w);
  hand_written<Model, N>(b.P).dynamics(b.x.q, b.x.v, b.us, b.ur, dq_hand, dv_hand);
  const double error = std::max((dq - dq_hand).cwiseAbs().maxCoeff(), (dv - dv_hand).cwiseAbs().maxCoeff());
  st.counters["check_err"] = error;
  if (!(error <= 1e-12 * (1.0 + dv_hand.cwiseAbs().maxCoeff()))) {
    st.SkipWithError("the generated dynamics and the closed form disagree at the benchmark state");
    return false;
  }
  return true;
}

void per_robot(benchmark::State& st, int robots) {
  st.counters["robots"] = robots;
  st.counters["ns/robot"] = benchmark::Counter(static_cast<double>(st.iterations()) * robots,
                                               benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <class Model, int N>
void BM_HandWritten(benchmark::State& st) {
  if (!agrees<Model, N>(st)) return;
  Bench<Model> b;
  const HandWritten<N> h = hand_written<Model, N>(b.P);
  Vec<Model::n> dq;
  Vec<Model::nv> dv;
  for (auto _ : st) {
    benchmark::DoNotOptimize(b.x);
    h.dynamics(b.x.q, b.x.v, b.us, b.ur, dq, dv);
    benchmark::DoNotOptimize(dq);
    benchmark::DoNotOptimize(dv);
  }
  per_robot(st, N);
}

template <class Model, int N>
void BM_GeneratedReduced(benchmark::State& st) {
  if (!agrees<Model, N>(st)) return;
  Bench<Model> b;
  const auto w = std::make_unique<pcdgen::Workspace<Model>>();
  Vec<Model::n> dq;
  Vec<Model::nv> dv;
  unsigned status = pcdgen::status_ok;
  for (auto _ : st) {
    benchmark::DoNotOptimize(b.x);
    status |= pcdgen::reduced_dynamics_projected<Model>(b.P, b.x.q, b.x.v, b.us, b.ur, dq, dv, *w);
    benchmark::DoNotOptimize(dq);
    benchmark::DoNotOptimize(dv);
  }
  if (status != pcdgen::status_ok) st.SkipWithError(pcdgen::status_text(status));
  per_robot(st, N);
}

template <class Model, int N>
void BM_ClosedLoopSample(benchmark::State& st) {
  Bench<Model> b;
  const auto w_buffer = std::make_unique<pcdgen::Workspace<Model>>();
  const auto cs_buffer = std::make_unique<pcdgen::ControllerState<Model>>();
  pcdgen::Workspace<Model>& w = *w_buffer;
  pcdgen::ControllerState<Model>& cs = *cs_buffer;
  pcdgen::SampleRow<Model> row;
  Model::targets(b.P, b.G, cs.target_pbvc, cs.target_pbsc);
  cs.pbsc.start(b.P, b.G, b.x.q);
  const pcdgen::State<Model> x0 = b.x;
  unsigned status = pcdgen::status_ok;
  for (auto _ : st) {
    pcdgen::State<Model> x = x0;  // the same sample every time
    benchmark::DoNotOptimize(x);
    status |= pcdgen::control_step<Model>(b.P, b.G, pcdgen::Controller::pbsc, 0.0, x, w, cs, row);
    status |= pcdgen::rk4_step<Model>(b.P, x, row.c.u, 1e-3, w, /*evaluated=*/true);
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(row);
  }
  if (status != pcdgen::status_ok) st.SkipWithError(pcdgen::status_text(status));
  per_robot(st, N);
}

// The same sample with the traction check simulate() adds (runtime/pcdgen/traction.hpp), beside
// BM_ClosedLoopSample in the same run: the check is to cost at most 10 % of the sample
// (docs/performance.md).
template <class Model, int N>
void BM_ClosedLoopSampleTraction(benchmark::State& st) {
  Bench<Model> b;
  const auto w_buffer = std::make_unique<pcdgen::Workspace<Model>>();
  const auto cs_buffer = std::make_unique<pcdgen::ControllerState<Model>>();
  const auto monitor_buffer = std::make_unique<pcdgen::TractionMonitor<Model>>();
  pcdgen::Workspace<Model>& w = *w_buffer;
  pcdgen::ControllerState<Model>& cs = *cs_buffer;
  pcdgen::SampleRow<Model> row;
  pcdgen::TractionSummary traction;
  pcdgen::TractionMonitor<Model>& monitor = *monitor_buffer;
  monitor.prepare(b.P);
  Model::targets(b.P, b.G, cs.target_pbvc, cs.target_pbsc);
  cs.pbsc.start(b.P, b.G, b.x.q);
  const pcdgen::State<Model> x0 = b.x;
  unsigned status = pcdgen::status_ok;
  for (auto _ : st) {
    pcdgen::State<Model> x = x0;
    benchmark::DoNotOptimize(x);
    status |= pcdgen::control_step<Model>(b.P, b.G, pcdgen::Controller::pbsc, 0.0, x, w, cs, row);
    status |= pcdgen::rk4_step<Model>(b.P, x, row.c.u, 1e-3, w, /*evaluated=*/true,
                                      [&](const Vec<Model::n>& q, const Vec<Model::nv>& v, const Vec<Model::nv>& dv) {
                                        monitor.sample(b.P, q, v, dv, row.c.u, 0.0, traction);
                                      });
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(row);
    benchmark::DoNotOptimize(traction);
  }
  if (status != pcdgen::status_ok) st.SkipWithError(pcdgen::status_text(status));
  if (traction.samples == 0) st.SkipWithError("no traction sample");
  per_robot(st, N);
}

template <class Model, int N>
void register_formation() {
  const std::string s = "<" + std::to_string(N) + ">";
  benchmark::RegisterBenchmark(("BM_HandWritten" + s).c_str(), BM_HandWritten<Model, N>);
  benchmark::RegisterBenchmark(("BM_GeneratedReduced" + s).c_str(), BM_GeneratedReduced<Model, N>);
  benchmark::RegisterBenchmark(("BM_ClosedLoopSample" + s).c_str(), BM_ClosedLoopSample<Model, N>);
  benchmark::RegisterBenchmark(("BM_ClosedLoopSampleTraction" + s).c_str(), BM_ClosedLoopSampleTraction<Model, N>);
}

}  // namespace

int main(int argc, char** argv) {
  register_formation<pcdgen_sys_formation4::Model, 4>();
  register_formation<pcdgen_sys_formation16::Model, 16>();
  register_formation<pcdgen_sys_formation64::Model, 64>();
  register_formation<pcdgen_sys_formation256::Model, 256>();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
