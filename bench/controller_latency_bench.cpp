// time_: the latency of the deployable controller's update() (runtime/pcdgen/controller.hpp), the
// figure a real-time loop is sized by: its distribution over 10^6 calls in a closed loop (the
// plant an RK4 over the generated dynamics, outside the timing), for the hopping robot, the coin,
// the 4-robot formation and the ring formations of 16, 64 and 256 robots. Beside it, in the same
// run: control_step() alone at the same states (the update's cost beyond the control law is the
// least-squares v and the limits), and the control period each system runs at (the spec's rate,
// else its integration step), as the fraction of it one update takes at the median and at p99.9.
// After the stop rule fires the loop holds r at its target and the updates go on being timed.
// Wall-clock time on a shared machine: read the ratios, not the nanoseconds.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "pcdgen/controller.hpp"
#include "pcdgen/simulation.hpp"

#include "formation16/formation16.hpp"
#include "formation256/formation256.hpp"
#include "formation64/formation64.hpp"
#include "hopping_robot/hopping_robot.hpp"
#include "vertical_coin/vertical_coin.hpp"
#include "wmr_formation4/wmr_formation4.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double nanoseconds(Clock::duration d) { return std::chrono::duration<double, std::nano>(d).count(); }

double quantile(const std::vector<double>& sorted, double q) {
  return sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(q * static_cast<double>(sorted.size())))];
}

template <class Model>
void measure(const char* name, int robots, long calls) {
  const typename Model::Params P;
  const auto loop = std::make_unique<pcdgen::ControlLoop<Model>>();
  typename pcdgen::ControlLoop<Model>::Config config;
  config.controller = pcdgen::Controller::pbsc;
  const double period = Model::default_control_rate > 0 ? 1.0 / Model::default_control_rate : Model::default_dt;
  config.period = period;
  loop->configure(config);
  pcdgen::State<Model> x;
  pcdgen::Vec<Model::n> qdot;
  Model::initial_state(P, loop->gains(), x.q, qdot);
  const auto k = std::make_unique<typename Model::Kinematics>();
  x.v = pcdgen::shape_velocity<Model>(P, x.q, qdot, *k);
  const auto w = std::make_unique<pcdgen::Workspace<Model>>();
  loop->activate(0.0, x.q, qdot);
  // The baseline: control_step() on a state of its own, at the same states as the loop's.
  const auto bw = std::make_unique<pcdgen::Workspace<Model>>();
  const auto bcs = std::make_unique<pcdgen::ControllerState<Model>>();
  const auto row = std::make_unique<pcdgen::SampleRow<Model>>();
  Model::targets(P, loop->gains(), bcs->target_pbvc, bcs->target_pbsc);
  bcs->pbsc.settings = config.thresholds;
  bcs->pbsc.start(P, loop->gains(), x.q);
  std::vector<double> update_ns, step_ns;
  update_ns.reserve(calls);
  step_ns.reserve(calls);
  pcdgen::Vec<Model::ni> u;
  long refused = 0;
  for (long i = 0; i < calls; ++i) {
    const double t = i * period;
    Model::kinematics(P, x.q, *k);
    pcdgen::pattern_times(k->S, x.v, qdot);
    const auto a = Clock::now();
    const unsigned status = loop->update(t, x.q, qdot, u);
    const auto b = Clock::now();
    pcdgen::control_step<Model>(P, loop->gains(), config.controller, t, x, *bw, *bcs, *row);
    const auto c = Clock::now();
    update_ns.push_back(nanoseconds(b - a));
    step_ns.push_back(nanoseconds(c - b));
    refused += (status & pcdgen::control_refused) != 0;
    pcdgen::rk4_step<Model>(P, x, u, period, *w);
  }
  std::sort(update_ns.begin(), update_ns.end());
  std::sort(step_ns.begin(), step_ns.end());
  const double median = quantile(update_ns, 0.5), p999 = quantile(update_ns, 0.999);
  std::printf("%-16s %5d %9.0f %9.0f %9.0f %9.0f %10.0f %8.2f %9.0f %8.4f%% %8.4f%% %7ld\n", name, robots, median,
              quantile(update_ns, 0.99), p999, update_ns.back(), median / robots, median / quantile(step_ns, 0.5),
              period * 1e6, 100 * median * 1e-9 / period, 100 * p999 * 1e-9 / period, refused);
}

}  // namespace

int main(int argc, char** argv) {
  const long calls = argc > 1 ? std::atol(argv[1]) : 1000000;
  std::printf("update() latency over %ld calls of PBSC in a closed loop [ns]\n", calls);
  std::printf("%-16s %5s %9s %9s %9s %9s %10s %8s %9s %9s %9s %7s\n", "system", "robots", "median", "p99", "p99.9",
              "max", "med/robot", "/step", "period_us", "med/T", "p99.9/T", "refused");
  measure<pcdgen_sys_hopping_robot::Model>("hopping_robot", 1, calls);
  measure<pcdgen_sys_vertical_coin::Model>("vertical_coin", 1, calls);
  measure<pcdgen_sys_wmr_formation4::Model>("wmr_formation4", 4, calls);
  measure<pcdgen_sys_formation16::Model>("formation16", 16, calls);
  measure<pcdgen_sys_formation64::Model>("formation64", 64, calls);
  measure<pcdgen_sys_formation256::Model>("formation256", 256, calls);
  return 0;
}
