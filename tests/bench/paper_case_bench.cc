// Google Benchmark: the paper case with the direct (reference) and the modal solver. Run with
//   build/wheeltrack_bench --benchmark_repetitions=5
// `wheeltrack bench CASE` measures the same in one process and checks the agreement.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "integration/dense_eigen.h"
#include "integration/modal_kernels.h"
#include "model/case_io.h"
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

// A support never seen before in the process, 10 to 40 % from the paper's: pad stiffness up,
// top ballast spring down (a golden-ratio sequence, so that no two calls repeat).
void ChangeSupport(wt::Case* c) {
  static int calls = 0;
  const double fraction = std::fmod(0.6180339887498949 * ++calls, 1.0);
  c->track.support.pad_stiffness *= 1.1 + 0.3 * fraction;
  c->track.support.ballast_stiffness[0] *= 0.9 - 0.3 * fraction;
}

// Modal setup of new supports, exact: a full undamped eigensolution each time.
void BM_PaperCaseModalSetupExact(benchmark::State& state) {
  const wt::Case base = PaperCase(wt::SolverKind::kModal);
  for (auto _ : state) {
    wt::Case c = base;
    ChangeSupport(&c);
    wt::Simulation simulation(c);
    simulation.PrepareSolver();
    benchmark::DoNotOptimize(simulation.modes()->size());
  }
}
BENCHMARK(BM_PaperCaseModalSetupExact)->Unit(benchmark::kMillisecond)->Iterations(5);

// The same with integration.modal_basis_reuse: subspace iteration from the paper track's basis
// (the reference, set up once outside the timing).
void BM_PaperCaseModalSetupReused(benchmark::State& state) {
  wt::Case base = PaperCase(wt::SolverKind::kModal);
  base.integration.modal_basis_reuse = true;
  wt::Simulation(base).PrepareSolver();
  double iterations = 0;
  for (auto _ : state) {
    wt::Case c = base;
    ChangeSupport(&c);
    wt::Simulation simulation(c);
    simulation.PrepareSolver();
    iterations += simulation.modes()->basis().iterations;
    benchmark::DoNotOptimize(simulation.modes()->size());
  }
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PaperCaseModalSetupReused)->Unit(benchmark::kMillisecond)->Iterations(5);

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

// Lower bounds of a modal run of the paper case: only the modal algebra, at the paper case's
// sizes, on random data (the values do not change the cost). `wheeltrack bench` is the
// measurement; these say how far the modal design can go on this machine.
struct ModalSizes {
  int steps, modes, contact_rows, displacement_rows, motion_rows;
};
ModalSizes PaperCaseModalSizes() {
  const wt::Case c = PaperCase(wt::SolverKind::kModal);
  wt::Simulation simulation(c);
  simulation.PrepareSolver();
  ModalSizes sizes;
  sizes.steps = static_cast<int>(std::lround(c.simulation.duration / c.simulation.time_step));
  sizes.modes = simulation.modes()->size();
  // The rail DOFs (w, theta) of the elements the contact zone spans.
  const double element = c.track.sleeper_spacing / c.track.elements_per_bay;
  const int elements = static_cast<int>(std::ceil(2 * c.contact.zone_half_width / element)) + 1;
  sizes.contact_rows = 2 * (elements + 1);
  // Every sleeper column (sleeper and ballast layers, u); every rail node (u, v and a).
  sizes.displacement_rows = static_cast<int>(c.output.sleepers.size()) *
                            (1 + static_cast<int>(c.track.support.ballast_mass.size()));
  sizes.motion_rows = static_cast<int>(c.output.rail_nodes.size());
  return sizes;
}

std::vector<double> RandomVector(std::mt19937* generator, int size) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> v(size);
  for (double& x : v) x = 1e-3 * uniform(*generator);
  return v;
}

// The modal solver's per-step kernels for a whole run, nothing else: the contact's free
// response (u and v), the modal update, the observed DOFs. No contact, no Newton, no output.
void BM_PaperCaseModalKernelsOnly(benchmark::State& state) {
  const ModalSizes n = PaperCaseModalSizes();
  std::mt19937 generator(1);
  auto random = [&](int size) { return RandomVector(&generator, size); };
  const std::vector<double> contact_re = random(n.contact_rows * n.modes),
                            contact_im = random(n.contact_rows * n.modes),
                            displacement_re = random(n.displacement_rows * n.modes),
                            displacement_im = random(n.displacement_rows * n.modes),
                            motion_re = random(n.motion_rows * n.modes),
                            motion_im = random(n.motion_rows * n.modes);
  std::vector<std::vector<double>> modal(14);
  for (auto& v : modal) v = random(n.modes);
  std::vector<double> decay_re(n.modes, 0.99), decay_im(n.modes, 0.01), force(n.contact_rows, 1.0);
  std::vector<double> out_u(n.displacement_rows + n.contact_rows), out_v(out_u.size()),
      out_a(out_u.size());
  using wt::modal_kernels::ComplexSpan;
  for (auto _ : state) {
    for (int step = 0; step < n.steps; ++step) {
      const ComplexSpan predictor[] = {{modal[0].data(), modal[1].data()},
                                       {modal[2].data(), modal[3].data()}};
      double* const two[] = {out_u.data(), out_v.data()};
      wt::modal_kernels::RealProjection(n.modes, n.contact_rows, contact_re.data(),
                                        contact_im.data(), 2, predictor, two);
      force[0] = 1.0 + 1e-9 * out_u[0];
      wt::modal_kernels::TrapezoidalUpdate(
          n.modes, n.contact_rows, contact_re.data(), contact_im.data(), force.data(),
          decay_re.data(), decay_im.data(), modal[4].data(), modal[5].data(), modal[6].data(),
          modal[7].data(), modal[4].data(), modal[0].data(), modal[1].data(), modal[2].data(),
          modal[3].data(), modal[8].data(), modal[9].data(), modal[10].data(), modal[11].data(),
          modal[12].data(), modal[13].data());
      const ComplexSpan eta[] = {{modal[8].data(), modal[9].data()},
                                 {modal[10].data(), modal[11].data()},
                                 {modal[12].data(), modal[13].data()}};
      double* const one[] = {out_u.data()};
      wt::modal_kernels::RealProjection(n.modes, n.displacement_rows, displacement_re.data(),
                                        displacement_im.data(), 1, eta, one);
      double* const three[] = {out_u.data(), out_v.data(), out_a.data()};
      wt::modal_kernels::RealProjection(n.modes, n.motion_rows, motion_re.data(), motion_im.data(),
                                        3, eta, three);
      benchmark::DoNotOptimize(out_a[0]);
    }
  }
  state.counters["modes"] = n.modes;
  state.counters["contact_rows"] = n.contact_rows;
}
BENCHMARK(BM_PaperCaseModalKernelsOnly)->Unit(benchmark::kMillisecond);

// The observed DOFs alone, as if the modal states of a whole run were stored and projected
// afterwards in blocks of 1000 steps by one optimised matrix product each (OpenBLAS dgemm):
// [Re phi, -Im phi] (rows x 2 modes) times [Re eta; Im eta] (2 modes x 1000), with a row for
// each sleeper column DOF (u) and three for each rail node (u, v, a).
void BM_PaperCaseObservedDofsBlocked(benchmark::State& state) {
  const ModalSizes n = PaperCaseModalSizes();
  const int rows = n.displacement_rows + 3 * n.motion_rows, block = 1000;
  const Eigen::MatrixXd shapes = Eigen::MatrixXd::Random(rows, 2 * n.modes);
  const Eigen::MatrixXd states = Eigen::MatrixXd::Random(2 * n.modes, block);
  for (auto _ : state)
    for (int done = 0; done < n.steps; done += block)
      benchmark::DoNotOptimize(wt::RealProduct(shapes, states)(0, 0));
  state.counters["rows"] = rows;
  state.counters["FLOPS"] = benchmark::Counter(
      2.0 * rows * 2 * n.modes * static_cast<double>(n.steps / block * block),
      benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
}
BENCHMARK(BM_PaperCaseObservedDofsBlocked)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
