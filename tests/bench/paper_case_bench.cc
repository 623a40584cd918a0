// Google Benchmark: the paper case with the direct (reference) solver. Run with
//   build/wheeltrack_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "io/case_io.h"
#include "model/simulation.h"

namespace {

wt::Case PaperCase() {
  return wt::LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml");
}

// Full run: static solve, factorisation and 80,000 steps.
void BM_PaperCaseDirect(benchmark::State& state) {
  const wt::Case c = PaperCase();
  for (auto _ : state) {
    wt::Simulation simulation(c);
    benchmark::DoNotOptimize(simulation.Run().summary.peak_force);
  }
}
BENCHMARK(BM_PaperCaseDirect)->Unit(benchmark::kMillisecond)->Iterations(1);

// Setup only: assembly, static equilibrium.
void BM_PaperCaseSetup(benchmark::State& state) {
  const wt::Case c = PaperCase();
  for (auto _ : state) {
    wt::Simulation simulation(c);
    benchmark::DoNotOptimize(simulation.SolveStatic().wheel_load);
  }
}
BENCHMARK(BM_PaperCaseSetup)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
