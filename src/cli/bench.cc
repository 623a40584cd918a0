// wheeltrack bench CASE: the fast (modal) solver against the direct reference, in one process.
#include <algorithm>
#include <array>
#include <barrier>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "base/errors.h"
#include "cli/commands.h"
#include "integration/dense_eigen.h"
#include "model/case_io.h"
#include "model/simulation.h"
#include "model/solver_comparison.h"

namespace wt {

namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// One calibration-style evaluation: a new parameter set, its setup (assembly and modes) and
// its run. With a barrier, the run waits until every thread at it has finished its setup.
struct Evaluation {
  std::chrono::steady_clock::time_point start, setup_done, run_done;
  double setup_s() const { return std::chrono::duration<double>(setup_done - start).count(); }
  double total_s() const { return std::chrono::duration<double>(run_done - start).count(); }
};
Evaluation Evaluate(const Case& c, std::barrier<>* meeting = nullptr) {
  Evaluation e;
  e.start = std::chrono::steady_clock::now();
  Simulation simulation(c);
  simulation.PrepareSolver();
  e.setup_done = std::chrono::steady_clock::now();
  if (meeting) meeting->arrive_and_wait();
  simulation.Run();
  e.run_done = std::chrono::steady_clock::now();
  return e;
}

}  // namespace

int RunBench(const BenchOptions& options) {
  if (options.repeat < 1) throw InputError("--repeat", "", "must be at least 1");
  Case base = LoadCase(options.case_file, options.overrides);
  if (base.output.rail_nodes.empty() && base.output.rail_positions.empty())
    throw InputError(options.case_file, "output.rail_nodes",
                     "the benchmark compares rail accelerations: give at least one rail node");
  base.output.rail_accel_lowpass_hz = 5000.0;
  Case direct = base, fast = base;
  direct.integration.solver = SolverKind::kDirect;
  fast.integration.solver = SolverKind::kModal;
  ValidateCase(fast, options.case_file);
  const bool log = !options.quiet;

  if (log) std::cerr << "bench: direct reference run...\n";
  auto start = std::chrono::steady_clock::now();
  Simulation direct_simulation(direct);
  const SimulationResult reference = direct_simulation.Run();
  const double direct_s = Seconds(start);

  if (log) std::cerr << "bench: modal setup and " << options.repeat << " runs...\n";
  start = std::chrono::steady_clock::now();
  Simulation fast_simulation(fast);
  fast_simulation.PrepareSolver();
  const double first_setup_s = Seconds(start);  // with the process's one-off warm-up
  std::vector<double> run_times;
  SimulationResult result;
  for (int i = 0; i < options.repeat; ++i) {
    start = std::chrono::steady_clock::now();
    result = fast_simulation.Run();
    run_times.push_back(Seconds(start));
  }
  const double fast_s = Median(run_times);
  const SolverDeviation deviation = CompareRuns(reference, result);

  // After a track parameter changes: a new model, its modes and a run.
  if (log) std::cerr << "bench: " << options.repeat << " runs after a parameter change...\n";
  std::vector<double> changed_times, setup_times;
  // Distinct parameter sets throughout, so that no evaluation finds its modes cached.
  std::vector<Case> changed_cases;
  for (int i = 0; i < 5 * options.repeat; ++i) {
    Case c = fast;
    c.track.support.pad_stiffness *= 1.0 + 1e-3 * (i + 1);
    changed_cases.push_back(c);
  }
  for (int i = 0; i < options.repeat; ++i) {
    const Evaluation e = Evaluate(changed_cases[i]);
    setup_times.push_back(e.setup_s());
    changed_times.push_back(e.total_s());
  }
  const double changed_s = Median(changed_times), setup_s = Median(setup_times);

  // Throughput: two independent evaluations one after the other, then two more in two threads;
  // `repeat` rounds, the median of the rounds' ratios (a ratio within one round is robust to
  // the drift of a shared machine's speed). The threads meet at a barrier between the setup and
  // the run, so that each phase's speed-up is measured on its own.
  std::vector<double> speedups, setup_speedups, run_speedups;
  if (options.throughput) {
    if (log) std::cerr << "bench: throughput in two threads...\n";
    for (int round = 0; round < options.repeat; ++round) {
      const Case* cases = &changed_cases[options.repeat + 4 * round];
      double serial_setup_s = 0.0, serial_s = 0.0;  // from construction to the run's end
      for (int i = 0; i < 2; ++i) {
        const Evaluation e = Evaluate(cases[i]);
        serial_setup_s += e.setup_s();
        serial_s += e.total_s();
      }
      std::array<Evaluation, 2> parallel;
      std::barrier meeting(2);
      const auto begin = std::chrono::steady_clock::now();
      {
        std::vector<std::thread> workers;
        for (int w = 0; w < 2; ++w)
          workers.emplace_back([&, w] { parallel[w] = Evaluate(cases[2 + w], &meeting); });
        for (std::thread& t : workers) t.join();
      }
      const auto setup_end = std::max(parallel[0].setup_done, parallel[1].setup_done);
      const auto end = std::max(parallel[0].run_done, parallel[1].run_done);
      const double parallel_setup_s = std::chrono::duration<double>(setup_end - begin).count();
      const double parallel_run_s = std::chrono::duration<double>(end - setup_end).count();
      speedups.push_back(serial_s / (parallel_setup_s + parallel_run_s));
      setup_speedups.push_back(serial_setup_s / parallel_setup_s);
      run_speedups.push_back((serial_s - serial_setup_s) / parallel_run_s);
    }
  }

  std::ostringstream json;
  json << std::setprecision(6);
  json << "{\"case\": \"" << base.name << "\", \"steps\": " << result.summary.steps
       << ", \"dofs\": " << result.summary.dofs
       << ", \"modes\": " << (fast_simulation.modes() ? fast_simulation.modes()->size() : 0)
       << ", \"modal_cutoff_hz\": " << fast.integration.modal_cutoff_hz
       << ", \"direct_s\": " << direct_s << ", \"fast_s\": " << fast_s
       << ", \"fast_setup_s\": " << setup_s << ", \"fast_first_setup_s\": " << first_setup_s
       << ", \"fast_changed_s\": " << changed_s << ", \"ratio\": " << direct_s / fast_s
       << ", \"max_rel_dev\": {\"contact_force\": " << deviation.contact_force
       << ", \"penetration\": " << deviation.penetration
       << ", \"vehicle_accel\": " << deviation.vehicle_accel
       << ", \"rail_accel_lp5k\": " << deviation.rail_accel_lp5k << "}";
  auto throughput = [&](const char* key, const std::vector<double>& values) {
    json << ", \"" << key << "\": ";
    if (options.throughput)
      json << Median(values);
    else
      json << "null";
  };
  throughput("threads_speedup", speedups);
  throughput("threads_speedup_setup", setup_speedups);
  throughput("threads_speedup_run", run_speedups);
  json << ", \"repeat\": " << options.repeat << ", \"blas\": \"" << BlasLibrary() << "\"}";
  std::cout << json.str() << "\n";
  return 0;
}

}  // namespace wt
