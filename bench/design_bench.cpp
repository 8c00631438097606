// time_: `pcdgen design`'s pieces, each against a baseline measured in the same run:
//  - Ds(r) evaluated by a compiled expression vs GiNaC's subs + evalf (what Ipopt's callbacks
//    would otherwise cost);
//  - the separation distance D with the exact Lagrangian Hessian vs Ipopt's quasi-Newton;
//  - the D-optimal switching set of the coin and the 4-robot formation.
#include <benchmark/benchmark.h>

#include "analysis/front_half.hpp"
#include "analysis/gramian.hpp"
#include "analysis/numeric.hpp"
#include "design/design.hpp"

namespace {

using namespace pcdgen;

struct Loaded {
  Model model;
  Decomposition d;
  ControlTerms terms;
};

const Loaded& system(const std::string& name) {
  static std::map<std::string, Loaded> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    FrontHalf f = front_half(std::string(PCDGEN_SOURCE_DIR) + "/systems/" + name + ".yaml");
    it = cache.emplace(name, Loaded{std::move(f.model), std::move(f.decomposition), std::move(f.control)}).first;
  }
  return it->second;
}

void BM_DsCompiled(benchmark::State& state) {
  const Loaded& s = system("wmr_formation4");
  const DsField Ds(s.model, s.d);
  Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(s.model.nr(), 0.1, 0.9);
  for (auto _ : state) {
    r(0) += 1e-9;
    benchmark::DoNotOptimize(Ds.value(r));
  }
}
BENCHMARK(BM_DsCompiled);

void BM_DsGiNaCSubsBaseline(benchmark::State& state) {
  const Loaded& s = system("wmr_formation4");
  GiNaC::exmap at = s.model.parameter_values();
  double r0 = 0.1;
  for (auto _ : state) {
    r0 += 1e-9;
    for (unsigned i = 0; i < s.model.nr(); ++i) at[s.model.r[i].symbol] = r0 + 0.8 * i / (s.model.nr() - 1);
    benchmark::DoNotOptimize(evaluate(s.d.Ds, at));
  }
}
BENCHMARK(BM_DsGiNaCSubsBaseline);

void separation(benchmark::State& state, const char* name, bool exact) {
  const Loaded& s = system(name);
  DesignOptions o;
  o.exact_hessian = exact;
  const auto points = spec_switching_points(s.model);
  for (auto _ : state) {
    const SeparationDistance D = separation_distance(s.model, s.d, s.terms, points, o);
    state.counters["D"] = D.D;
    state.counters["iterations"] = D.solver.iterations;
  }
}
void BM_SeparationExactHessian(benchmark::State& state) { separation(state, "vertical_coin", true); }
void BM_SeparationQuasiNewtonBaseline(benchmark::State& state) { separation(state, "vertical_coin", false); }
BENCHMARK(BM_SeparationExactHessian)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SeparationQuasiNewtonBaseline)->Unit(benchmark::kMillisecond);

void switching(benchmark::State& state, const char* name) {
  const Loaded& s = system(name);
  for (auto _ : state) {
    const SwitchingDesign w = design_switching_set(s.model, s.d, DesignOptions{});
    state.counters["margin_ratio"] = w.margin / w.hand_margin;
  }
}
void BM_SwitchingDesignCoin(benchmark::State& state) { switching(state, "vertical_coin"); }
void BM_SwitchingDesignFormation4(benchmark::State& state) { switching(state, "wmr_formation4"); }
BENCHMARK(BM_SwitchingDesignCoin)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SwitchingDesignFormation4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
