// wheeltrack bench CASE: the fast (modal) solver against the direct reference, in one process.
#include <algorithm>
#include <array>
#include <barrier>
#include <chrono>
#include <cmath>
#include <exception>
#include <iostream>
#include <optional>
#include <thread>

#include "base/errors.h"
#include "base/format.h"
#include "base/json.h"
#include "cli/bench_eval.h"
#include "cli/commands.h"
#include "core/spec.h"  // calibration/
#include "frequency/frequency_response.h"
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
  std::optional<Simulation> simulation;
  try {
    simulation.emplace(c);
    simulation->PrepareSolver();
  } catch (...) {
    if (meeting) meeting->arrive_and_drop();  // the other thread must not wait for this one
    throw;
  }
  e.setup_done = std::chrono::steady_clock::now();
  if (meeting) meeting->arrive_and_wait();
  simulation->Run();
  e.run_done = std::chrono::steady_clock::now();
  return e;
}

// The figures are printed to 6 significant digits: timings on a shared machine mean no more.
constexpr int kBenchDigits = 6;

Json Rounded(double value) { return RoundToSignificant(value, kBenchDigits); }

// Distinct parameter sets throughout, so that no evaluation finds its modes cached: the pad
// stiffness changed by 0.1 % steps.
std::vector<Case> ChangedCases(const Case& fast, int count) {
  std::vector<Case> cases;
  for (int i = 0; i < count; ++i) {
    Case c = fast;
    c.track.support.pad_stiffness *= 1.0 + 1e-3 * (i + 1);
    cases.push_back(c);
  }
  return cases;
}

// The speed-ups of one throughput round.
struct ThroughputRound {
  double total, setup, run;
};

// Two independent evaluations one after the other, then two more in two threads. The threads
// meet at a barrier between the setup and the run, so that each phase's speed-up is measured on
// its own.
ThroughputRound MeasureThroughput(const Case* cases) {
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
    // An exception in a worker (Ctrl-C: wt::Interrupted) is rethrown here after both joined.
    std::array<std::exception_ptr, 2> failure;
    std::vector<std::thread> workers;
    for (int w = 0; w < 2; ++w)
      workers.emplace_back([&, w] {
        try {
          parallel[w] = Evaluate(cases[2 + w], &meeting);
        } catch (...) {
          failure[w] = std::current_exception();
        }
      });
    for (std::thread& t : workers) t.join();
    for (const std::exception_ptr& f : failure)
      if (f) std::rethrow_exception(f);
  }
  const auto setup_end = std::max(parallel[0].setup_done, parallel[1].setup_done);
  const auto end = std::max(parallel[0].run_done, parallel[1].run_done);
  const double parallel_setup_s = std::chrono::duration<double>(setup_end - begin).count();
  const double parallel_run_s = std::chrono::duration<double>(end - setup_end).count();
  return {serial_s / (parallel_setup_s + parallel_run_s), serial_setup_s / parallel_setup_s,
          (serial_s - serial_setup_s) / parallel_run_s};
}

// A 400-frequency receptance (log 10..5000 Hz) of the case's track, construction included: one
// force at the mid-track rail node, responses there and at the nearest sleeper (issue 14's
// figure, target <= 30 ms), the frequencies over `threads` threads as `wheeltrack receptance`
// does by default. Returns the seconds of one such computation.
double ReceptanceSeconds(const Case& c, int threads) {
  const auto start = std::chrono::steady_clock::now();
  const TrackFrequencyResponse response(c.rail, c.track);
  const TrackModel& track = response.track();
  TrackPoint node;
  node.index = (track.rail_nodes() + 1) / 2;
  std::vector<TrackPoint> responses = {node};
  if (track.discrete_supports()) {
    const double a = c.track.sleeper_spacing, x = PositionOf(track, node);
    TrackPoint sleeper;
    sleeper.kind = TrackPoint::Kind::kSleeper;
    sleeper.index = std::clamp(static_cast<int>(std::lround(x / a)) + 1, 1, track.sleepers());
    responses.push_back(sleeper);
  }
  std::vector<double> frequencies(400);
  for (int i = 0; i < 400; ++i) frequencies[i] = 10.0 * std::pow(500.0, i / 399.0);
  const Eigen::MatrixXcd h = response.Receptance(node, responses, frequencies, "", threads);
  WT_CHECK(h.allFinite(), "a finite receptance");
  return Seconds(start);
}

// What the benchmark measured, printed as one JSON object.
struct BenchFigures {
  size_t modes = 0;
  double direct_s = 0, fast_s = 0, setup_s = 0, first_setup_s = 0, changed_s = 0;
  double receptance_s = 0, receptance_one_thread_s = 0;
  int receptance_threads = 1;
  SolverDeviation deviation;
  std::vector<double> speedups, setup_speedups, run_speedups;  // one per throughput round
};

Json BenchJson(const BenchOptions& options, const Case& base, const Case& fast,
               const SimulationResult& result, const BenchFigures& f) {
  Json json = Json::object();
  json["case"] = base.name;
  json["steps"] = result.summary.steps;
  json["dofs"] = result.summary.dofs;
  json["modes"] = f.modes;
  json["modal_cutoff_hz"] = Rounded(fast.integration.modal_cutoff_hz);
  json["direct_s"] = Rounded(f.direct_s);
  json["fast_s"] = Rounded(f.fast_s);
  json["fast_setup_s"] = Rounded(f.setup_s);
  json["fast_first_setup_s"] = Rounded(f.first_setup_s);
  json["fast_changed_s"] = Rounded(f.changed_s);
  json["ratio"] = Rounded(f.direct_s / f.fast_s);
  json["receptance_400_ms"] = Rounded(1e3 * f.receptance_s);
  json["receptance_400_one_thread_ms"] = Rounded(1e3 * f.receptance_one_thread_s);
  json["receptance_threads"] = f.receptance_threads;
  json["max_rel_dev"] = {{"contact_force", Rounded(f.deviation.contact_force)},
                         {"penetration", Rounded(f.deviation.penetration)},
                         {"vehicle_accel", Rounded(f.deviation.vehicle_accel)},
                         {"rail_accel_lp5k", Rounded(f.deviation.rail_accel_lp5k)}};
  auto throughput = [&](const std::vector<double>& values) {
    return options.throughput ? Rounded(Median(values)) : Json();
  };
  json["threads_speedup"] = throughput(f.speedups);
  json["threads_speedup_setup"] = throughput(f.setup_speedups);
  json["threads_speedup_run"] = throughput(f.run_speedups);
  json["repeat"] = options.repeat;
  json["blas"] = BlasLibrary();
  return json;
}

// The bench of the case: the two solvers, the receptance, the throughput and a calibration's
// evaluation (cli/bench_eval.h).
Json CaseBench(const BenchOptions& options) {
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
  BenchFigures figures;

  if (log) std::cerr << "bench: direct reference run...\n";
  auto start = std::chrono::steady_clock::now();
  Simulation direct_simulation(direct);
  const SimulationResult reference = direct_simulation.Run();
  figures.direct_s = Seconds(start);

  if (log) std::cerr << "bench: modal setup and " << options.repeat << " runs...\n";
  start = std::chrono::steady_clock::now();
  Simulation fast_simulation(fast);
  fast_simulation.PrepareSolver();
  figures.first_setup_s = Seconds(start);  // with the process's one-off warm-up
  std::vector<double> run_times;
  SimulationResult result;
  for (int i = 0; i < options.repeat; ++i) {
    start = std::chrono::steady_clock::now();
    result = fast_simulation.Run();
    run_times.push_back(Seconds(start));
  }
  figures.fast_s = Median(run_times);
  figures.deviation = CompareRuns(reference, result);
  figures.modes = fast_simulation.modes() ? fast_simulation.modes()->size() : 0;

  // After a track parameter changes: a new model, its modes and a run.
  if (log) std::cerr << "bench: " << options.repeat << " runs after a parameter change...\n";
  const std::vector<Case> changed_cases = ChangedCases(fast, 5 * options.repeat);
  std::vector<double> changed_times, setup_times;
  for (int i = 0; i < options.repeat; ++i) {
    const Evaluation e = Evaluate(changed_cases[i]);
    setup_times.push_back(e.setup_s());
    changed_times.push_back(e.total_s());
  }
  figures.changed_s = Median(changed_times);
  figures.setup_s = Median(setup_times);

  // The track's receptance: median of `repeat` (at least 5) computations.
  if (log) std::cerr << "bench: 400-frequency receptance...\n";
  // On every core (what the command does) and on one (what each evaluation of a calibration's
  // parallel Jacobian gets), alternating so that both see the same load.
  figures.receptance_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<double> receptance_times, one_thread_times;
  for (int i = 0; i < std::max(5, options.repeat); ++i) {
    receptance_times.push_back(ReceptanceSeconds(base, figures.receptance_threads));
    one_thread_times.push_back(ReceptanceSeconds(base, 1));
  }
  figures.receptance_s = Median(receptance_times);
  figures.receptance_one_thread_s = Median(one_thread_times);

  // Throughput: `repeat` rounds, the median of the rounds' ratios (a ratio within one round is
  // robust to the drift of a shared machine's speed).
  if (options.throughput) {
    if (log) std::cerr << "bench: throughput in two threads...\n";
    for (int round = 0; round < options.repeat; ++round) {
      const ThroughputRound r = MeasureThroughput(&changed_cases[options.repeat + 4 * round]);
      figures.speedups.push_back(r.total);
      figures.setup_speedups.push_back(r.setup);
      figures.run_speedups.push_back(r.run);
    }
  }
  EvalBenchOptions eval;
  eval.case_file = options.case_file;
  eval.overrides = options.overrides;
  eval.eval_settings = EvalSettings(options.eval_settings);
  eval.log = log;
  EvalFigures eval_figures;
  if (options.eval)
    eval_figures = MeasureEvaluations(eval);
  else
    eval_figures.note = "--no-eval: no evaluation measured";
  Json json = BenchJson(options, base, fast, result, figures);
  AddEvalJson(eval, eval_figures, figures.direct_s, &json);
  return json;
}

}  // namespace

bool BenchOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (repeat < 1) return fail("--repeat: must be at least 1");
  if (case_file.empty() && calibration_spec.empty())
    return fail("bench: give a case file, a --calibration spec or both");
  EvalBenchOptions eval;
  eval.eval_settings = eval_settings;
  std::string reason;
  if (!eval.IsValid(&reason)) return fail("--eval-set: " + reason);
  return true;
}

int RunBench(const BenchOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("", "", why);
  // A bad spec fails before the case's minute of benchmark, with calibrate's one-line error.
  if (!options.calibration_spec.empty()) calib::LoadCalibrationSpec(options.calibration_spec);
  if (!options.case_file.empty()) {  // and so does a bad --eval-set
    std::vector<std::string> eval_overrides = options.overrides;
    for (const std::string& s : EvalSettings(options.eval_settings)) eval_overrides.push_back(s);
    LoadCase(options.case_file, eval_overrides);
  }
  Json json = options.case_file.empty() ? Json::object() : CaseBench(options);
  if (!options.calibration_spec.empty()) {
    if (!options.quiet) std::cerr << "bench: calibration " << options.calibration_spec << "...\n";
    json["calibration"] =
        CalibrationJson(MeasureCalibration(options.calibration_spec, options.quiet));
  }
  std::cout << json.dump() << "\n";
  return 0;
}

}  // namespace wt
