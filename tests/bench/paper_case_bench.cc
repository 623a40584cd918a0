// Google Benchmark: the paper case with the direct (reference) and the modal solver. Run with
//   build/wheeltrack_bench --benchmark_repetitions=5
// `wheeltrack bench CASE` measures the same in one process and checks the agreement.
#include <benchmark/benchmark.h>

#include "io/case_io.h"
#include "model/simulation.h"

namespace {

// A new pad stiffness for every call in the process, so that no parameter set finds its modes
// in ComplexModes::Shared's cache (repetitions re-run the same benchmark function).
double NextPadStiffnessFactor() {
  static int calls = 0;
  return 1.0 + 1e-4 * (++calls);
}

wt::Case PaperCase(wt::SolverKind solver) {
  wt::Case c = wt::LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml");
  c.integration.solver = solver;
  return c;
}

// Full run: static solve, factorisation and 80,000 steps.
void BM_PaperCaseDirect(benchmark::State& state) {
  const wt::Case c = PaperCase(wt::SolverKind::kDirect);
  for (auto _ : state) {
    wt::Simulation simulation(c);
    benchmark::DoNotOptimize(simulation.Run().summary.peak_force);
  }
}
BENCHMARK(BM_PaperCaseDirect)->Unit(benchmark::kMillisecond)->Iterations(1);

// Modal, fixed parameters: the complex modes are computed once, outside the timing.
void BM_PaperCaseModalRun(benchmark::State& state) {
  wt::Case c = PaperCase(wt::SolverKind::kModal);
  c.track.support.pad_stiffness *= NextPadStiffnessFactor();
  wt::Simulation simulation(c);
  simulation.PrepareSolver();
  for (auto _ : state) benchmark::DoNotOptimize(simulation.Run().summary.peak_force);
}
BENCHMARK(BM_PaperCaseModalRun)->Unit(benchmark::kMillisecond)->Iterations(1);

// Modal, one-off setup of a parameter set: assembly and complex modes.
void BM_PaperCaseModalSetup(benchmark::State& state) {
  wt::Case c = PaperCase(wt::SolverKind::kModal);
  for (auto _ : state) {
    c.track.support.pad_stiffness *= NextPadStiffnessFactor();
    wt::Simulation simulation(c);
    simulation.PrepareSolver();
    benchmark::DoNotOptimize(simulation.modes()->size());
  }
}
BENCHMARK(BM_PaperCaseModalSetup)->Unit(benchmark::kMillisecond)->Iterations(1);

// Modal after a parameter change: a new model, its modes and its run (one calibration
// evaluation).
void BM_PaperCaseModalChanged(benchmark::State& state) {
  wt::Case c = PaperCase(wt::SolverKind::kModal);
  for (auto _ : state) {
    c.track.support.pad_stiffness *= NextPadStiffnessFactor();
    wt::Simulation simulation(c);
    benchmark::DoNotOptimize(simulation.Run().summary.peak_force);
  }
}
BENCHMARK(BM_PaperCaseModalChanged)->Unit(benchmark::kMillisecond)->Iterations(1);

// Setup of the direct solver only: assembly, static equilibrium.
void BM_PaperCaseSetup(benchmark::State& state) {
  const wt::Case c = PaperCase(wt::SolverKind::kDirect);
  for (auto _ : state) {
    wt::Simulation simulation(c);
    benchmark::DoNotOptimize(simulation.SolveStatic().wheel_load);
  }
}
BENCHMARK(BM_PaperCaseSetup)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
