// time_: `pcdgen analyze` on formations of N robots (the whole pipeline: read, model, decompose,
// both reports), against a baseline measured in the same run: the textbook dense Christoffel
// loop, C_ij = Σ_k ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k over all n³ index triples.
#include <benchmark/benchmark.h>

#include "analysis/controllability.hpp"
#include "analysis/front_half.hpp"
#include "formation_spec.hpp"
#include "model/build_model.hpp"
#include "report/json_report.hpp"
#include "report/markdown_report.hpp"
#include "spec/spec_reader.hpp"

namespace {

using namespace pcdgen;

void BM_Analyze(benchmark::State& state) {
  const std::string text = bench::formation_spec(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const FrontHalf f = front_half_of_text(text, "formation.yaml", FrontHalfOptions::analysis());
    benchmark::DoNotOptimize(analysis_json(f.model, f.decomposition, "h").dump());
    benchmark::DoNotOptimize(analysis_markdown(f.model, f.decomposition, "h"));
  }
  state.counters["coordinates"] = 3.0 * static_cast<double>(state.range(0));
}
BENCHMARK(BM_Analyze)->Arg(4)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

// The controllability analysis on top: Lemma 3 and Chow per block with their exact singular sets
// (one Singular run for all blocks; identical blocks computed once) and the constraint's own.
void BM_AnalyzeWithControllability(benchmark::State& state) {
  const std::string text = bench::formation_spec(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const FrontHalf f = front_half_of_text(text, "formation.yaml", FrontHalfOptions::analysis());
    benchmark::DoNotOptimize(analyse_controllability(f.model, f.decomposition));
  }
  state.counters["coordinates"] = 3.0 * static_cast<double>(state.range(0));
}
BENCHMARK(BM_AnalyzeWithControllability)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_NaiveChristoffelBaseline(benchmark::State& state) {
  const Model model = build_model(read_spec_text(bench::formation_spec(static_cast<int>(state.range(0))), "f.yaml"));
  const auto q = model.q(), dq = model.dq();
  const unsigned n = model.n();
  for (auto _ : state) {
    GiNaC::matrix C(n, n);
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j) {
        GiNaC::ex c = 0;
        for (unsigned k = 0; k < n; ++k) {
          const auto& qk = GiNaC::ex_to<GiNaC::symbol>(q[k]);
          const auto& qj = GiNaC::ex_to<GiNaC::symbol>(q[j]);
          const auto& qi = GiNaC::ex_to<GiNaC::symbol>(q[i]);
          c += (model.M(i, j).diff(qk) + model.M(i, k).diff(qj) - model.M(j, k).diff(qi)) / 2 * dq[k];
        }
        C(i, j) = GiNaC::normal(c);
      }
    benchmark::DoNotOptimize(C);
  }
  state.counters["coordinates"] = 3.0 * static_cast<double>(state.range(0));
}
BENCHMARK(BM_NaiveChristoffelBaseline)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
