#include "run_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <random>

#include "base/format.h"
#include "base/interrupt.h"
#include "ceres/ceres_solver.h"
#include "core/wire.h"
#include "nlopt/nlopt_solver.h"

namespace wt::calib {

std::string MethodName(Method method) { return NloptMethodName(method); }

namespace {

bool IsCeres(Method m) {
  return m == Method::kCeresLevenbergMarquardt || m == Method::kCeresDogleg;
}
bool IsGlobal(Method m) {
  return m == Method::kDirectL || m == Method::kCrs2 || m == Method::kIsres || m == Method::kMlsl;
}

// Latin-hypercube starts in optimiser coordinates; the first is the initial point. Offsets
// that the start aligns keep their initial value.
std::vector<std::vector<double>> DesignStarts(const CalibrationProblem& problem, int starts,
                                              unsigned seed, bool aligned_offsets) {
  std::vector<std::vector<double>> design{problem.InitialPoint()};
  const int n = problem.num_parameters(), extra = starts - 1;
  if (extra <= 0) return design;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<std::vector<double>> columns(n);
  for (int j = 0; j < n; ++j) {
    std::vector<int> strata(extra);
    for (int k = 0; k < extra; ++k) strata[k] = k;
    std::shuffle(strata.begin(), strata.end(), random);
    const ParameterInfo& p = problem.parameters()[j];
    for (int k = 0; k < extra; ++k)
      columns[j].push_back(p.lower + (strata[k] + uniform(random)) / extra * (p.upper - p.lower));
  }
  for (int k = 0; k < extra; ++k) {
    std::vector<double> u(n);
    for (int j = 0; j < n; ++j) {
      const ParameterInfo& p = problem.parameters()[j];
      const bool keep = aligned_offsets && p.kind == ParameterInfo::Kind::kOffset;
      u[j] = keep ? p.initial : columns[j][k];
    }
    design.push_back(u);
  }
  return design;
}

// Starts whose cost is within this of the best reached the same minimum, up to the noise of
// the optimisers' stopping: 0.5 (a change of 1 in chi^2 = |r|^2, the scale of one standard
// error of one parameter) plus 1e-3 of the cost.
constexpr double kSameMinimumCost = 0.5;
constexpr double kSameMinimumRelative = 1e-3;
// Two minima are distinct when some parameter differs by more than 3 standard errors (or, with
// no finite standard error, by more than 1 % of its range in optimiser coordinates).
constexpr double kDistinctStandardErrors = 3.0;
constexpr double kDistinctRangeFraction = 0.01;

// The spread of the starts that reached the best minimum, and a warning for each of them that
// ended in a distinct minimum.
void DescribeSpread(const CalibrationProblem& problem, CalibrationRun& run) {
  StartSpread& spread = run.spread;
  const int n = problem.num_parameters();
  spread.cost_tolerance = kSameMinimumCost + kSameMinimumRelative * run.best.cost;
  spread.min.assign(n, INFINITY);
  spread.max.assign(n, -INFINITY);
  for (int k = 0; k < static_cast<int>(run.starts.size()); ++k) {
    const SolverOutcome& s = run.starts[k];
    if (!std::isfinite(s.cost) || s.cost - run.best.cost > spread.cost_tolerance) continue;
    spread.starts.push_back(k);
    spread.cost_min = std::isnan(spread.cost_min) ? s.cost : std::min(spread.cost_min, s.cost);
    spread.cost_max = std::isnan(spread.cost_max) ? s.cost : std::max(spread.cost_max, s.cost);
    for (int j = 0; j < n; ++j) {
      const double x = problem.ToPhysical(j, s.u[j]);
      spread.min[j] = std::min(spread.min[j], x);
      spread.max[j] = std::max(spread.max[j], x);
    }
    if (k == run.best_start) continue;
    // A start that the next one polished ended near the best by construction, short of it.
    if (k + 1 < static_cast<int>(run.start_logs.size()) && run.start_logs[k + 1].polish) continue;
    for (int j = 0; j < n; ++j) {
      const ParameterInfo& p = problem.parameters()[j];
      const ParameterEstimate& e = run.analysis.parameters[j];
      const double se_u = e.log ? e.standard_error / e.value : e.standard_error;
      const double apart = std::abs(s.u[j] - run.best.u[j]);
      const bool has_se = std::isfinite(se_u) && se_u > 0;
      if (has_se ? apart > kDistinctStandardErrors * se_u
                 : apart > kDistinctRangeFraction * (p.upper - p.lower)) {
        run.analysis.warnings.push_back(
            "start " + std::to_string(k + 1) + " ended in a distinct minimum close in cost (" +
            FormatSignificant(s.cost, 6) + " against the best " +
            FormatSignificant(run.best.cost, 6) + ") with " + p.name + " = " +
            FormatSignificant(problem.ToPhysical(j, s.u[j]), 4) + " (best " +
            FormatSignificant(e.value, 4) + ", " +
            (has_se ? FormatSignificant(apart / se_u, 3) + " standard errors apart"
                    : FormatSignificant(100 * apart / (p.upper - p.lower), 3) +
                          " % of its range apart") +
            "): the data may not choose between them");
        break;
      }
    }
  }
}

SolverOutcome Solve(const CalibrationProblem& problem, std::span<const double> u0,
                    const OptimizerSettings& settings, double band_hz) {
  return IsCeres(settings.method) ? SolveWithCeres(problem, u0, settings, band_hz)
                                  : SolveWithNlopt(problem, u0, settings, band_hz);
}

// A band stage only needs to reach the basin of the next: it stops at this relative change
// of its cost (or the spec's tolerance, if looser).
constexpr double kBandStageTolerance = 1e-4;
// Each band stage may use at most this fraction of the start's budget, and all of them
// together at most kBandStagesBudget: the full band keeps at least half.
constexpr double kBandStageBudget = 0.25;
constexpr double kBandStagesBudget = 0.5;

bool HasFittedOffsets(const CalibrationProblem& problem) {
  for (const ParameterInfo& p : problem.parameters())
    if (p.kind == ParameterInfo::Kind::kOffset) return true;
  return false;
}

// One start of the staged strategy (spec.h, Strategy): align, band stages, full band. A polish
// (fresh = false) is the full band alone, from u0 as it is.
SolverOutcome SolveStaged(const CalibrationProblem& problem, const std::vector<double>& u0,
                          const OptimizerSettings& settings, bool fresh, StartLog* log) {
  std::vector<double> u = u0;
  if (fresh && HasFittedOffsets(problem)) {
    log->alignment = problem.AlignOffsets(u, settings.envelope_hz, &log->alignment_error);
    if (!log->alignment_error.empty())
      std::cerr << "calibrate: the offsets keep their start values: the simulation at the start "
                   "failed ("
                << log->alignment_error << ")\n";
    for (const OffsetAlignment& a : log->alignment) {
      u[a.parameter] = problem.ToScaled(a.parameter, a.offset);
      if (std::isfinite(a.correlation))
        std::cerr << "calibrate: aligned " << a.name << ": " << FormatSignificant(a.from, 6)
                  << " -> " << FormatSignificant(a.offset, 6) << " s (envelope correlation "
                  << FormatSignificant(a.correlation, 3) << ")\n";
      else
        std::cerr << "calibrate: " << a.name << " keeps " << FormatSignificant(a.from, 6)
                  << " s: an envelope is constant, there is no event to align\n";
    }
  }
  long used = 0;
  int iterations = 0;
  const bool local = !IsGlobal(settings.method);
  const std::vector<double> bands =
      local && fresh ? settings.band_stages_hz : std::vector<double>{};
  for (double band : bands) {
    if (InterruptRequested() || band >= problem.max_channel_cutoff_hz()) break;
    OptimizerSettings stage = settings;
    const double share = std::min(kBandStageBudget, kBandStagesBudget / bands.size());
    stage.max_evaluations = std::max(1, static_cast<int>(share * settings.max_evaluations));
    if (used + stage.max_evaluations > kBandStagesBudget * settings.max_evaluations) break;
    stage.relative_tolerance = std::max(settings.relative_tolerance, kBandStageTolerance);
    const SolverOutcome outcome = Solve(problem, u, stage, band);
    std::cerr << "calibrate: band " << FormatSignificant(band, 6) << " Hz: cost "
              << FormatSignificant(outcome.cost, 6) << " (" << outcome.termination << ")\n";
    log->stages.push_back({band, outcome.cost, outcome.evaluations, outcome.termination});
    used += outcome.evaluations;
    iterations += outcome.iterations;
    if (outcome.termination == "interrupted") break;
    if (std::isfinite(outcome.cost)) u = outcome.u;
  }
  OptimizerSettings full = settings;
  full.max_evaluations = std::max(1, settings.max_evaluations - static_cast<int>(used));
  SolverOutcome outcome = Solve(problem, u, full, 0.0);
  log->stages.push_back({0.0, outcome.cost, outcome.evaluations, outcome.termination});
  if (used > 0 && outcome.termination.rfind("evaluation budget", 0) == 0)
    outcome.termination = "evaluation budget of " + std::to_string(settings.max_evaluations) +
                          " exhausted (optimizer.max_evaluations, per start; " +
                          std::to_string(used) + " of them in the band stages)";
  outcome.evaluations += used;
  outcome.iterations += iterations;
  return outcome;
}

// One start from u0 as RunCalibration's loop runs it (a polish skips the staged bands).
SolverOutcome RunStart(const CalibrationProblem& problem, const std::vector<double>& u0,
                       bool polish, StartLog* log) {
  const OptimizerSettings& settings = problem.spec().optimizer;
  return settings.strategy == Strategy::kStaged ? SolveStaged(problem, u0, settings, !polish, log)
                                                : Solve(problem, u0, settings, 0.0);
}

// A start's result as StartTask sends it: its outcome and log, then the evaluations and model
// runs of its problem, for CalibrationProblem::Adopt.
struct StartResult {
  SolverOutcome outcome;
  StartLog log;
  std::vector<EvaluationRecord> records;
  std::vector<CalibrationProblem::ModelRun> runs;
};

std::string EncodeStart(const StartResult& r) {
  std::string b;
  const SolverOutcome& o = r.outcome;
  PutDoubles(b, o.start);
  PutDoubles(b, o.u);
  Put(b, o.cost);
  Put(b, o.iterations);
  Put(b, o.evaluations);
  PutText(b, o.termination);
  Put(b, o.success);
  PutDoubles(b, o.cost_history);
  PutText(b, o.brief_report);
  Put(b, static_cast<uint64_t>(r.log.alignment.size()));
  for (const OffsetAlignment& a : r.log.alignment) {
    Put(b, a.parameter);
    PutText(b, a.name);
    for (double x : {a.from, a.offset, a.correlation}) Put(b, x);
  }
  PutText(b, r.log.alignment_error);
  Put(b, static_cast<uint64_t>(r.log.stages.size()));
  for (const StageSummary& s : r.log.stages) {
    Put(b, s.band_hz);
    Put(b, s.cost);
    Put(b, s.evaluations);
    PutText(b, s.termination);
  }
  Put(b, r.log.polish);
  Put(b, static_cast<uint64_t>(r.records.size()));
  for (const EvaluationRecord& e : r.records) {
    PutDoubles(b, e.physical);
    for (double x : {e.cost, e.wall_s}) Put(b, x);
    PutText(b, e.status);
    PutText(b, e.purpose);
  }
  Put(b, static_cast<uint64_t>(r.runs.size()));
  for (const CalibrationProblem::ModelRun& m : r.runs) {
    PutDoubles(b, m.model_values);
    Put(b, m.ok);
    Put(b, m.interrupted);
    PutText(b, m.error);
  }
  return b;
}

StartResult DecodeStart(const std::string& bytes) {
  WireReader in(bytes);
  StartResult r;
  SolverOutcome& o = r.outcome;
  o.start = in.GetDoubles();
  o.u = in.GetDoubles();
  o.cost = in.Get<double>();
  o.iterations = in.Get<int>();
  o.evaluations = in.Get<long>();
  o.termination = in.GetText();
  o.success = in.Get<bool>();
  o.cost_history = in.GetDoubles();
  o.brief_report = in.GetText();
  r.log.alignment.resize(in.Get<uint64_t>());
  for (OffsetAlignment& a : r.log.alignment) {
    a.parameter = in.Get<int>();
    a.name = in.GetText();
    a.from = in.Get<double>();
    a.offset = in.Get<double>();
    a.correlation = in.Get<double>();
  }
  r.log.alignment_error = in.GetText();
  r.log.stages.resize(in.Get<uint64_t>());
  for (StageSummary& s : r.log.stages) {
    s.band_hz = in.Get<double>();
    s.cost = in.Get<double>();
    s.evaluations = in.Get<long>();
    s.termination = in.GetText();
  }
  r.log.polish = in.Get<bool>();
  r.records.resize(in.Get<uint64_t>());
  for (EvaluationRecord& e : r.records) {
    e.physical = in.GetDoubles();
    e.cost = in.Get<double>();
    e.wall_s = in.Get<double>();
    e.status = in.GetText();
    e.purpose = in.GetText();
  }
  r.runs.resize(in.Get<uint64_t>());
  for (CalibrationProblem::ModelRun& m : r.runs) {
    m.model_values = in.GetDoubles();
    m.ok = in.Get<bool>();
    m.interrupted = in.Get<bool>();
    m.error = in.GetText();
  }
  return r;
}

// The starts of `design` as tasks of `executor`, in start order (nullopt: not run, interrupted).
std::vector<std::optional<StartResult>> MapStarts(Executor& executor,
                                                  const std::vector<std::vector<double>>& design) {
  std::vector<std::string> requests;
  for (const std::vector<double>& u0 : design) {
    std::string request;
    PutDoubles(request, u0);
    requests.push_back(std::move(request));
  }
  std::vector<std::optional<StartResult>> results(design.size());
  executor.Map(requests, [&](size_t k, std::string&& bytes) { results[k] = DecodeStart(bytes); });
  return results;
}

}  // namespace

bool StartsRunApart(const OptimizerSettings& settings) {
  return !IsGlobal(settings.method) && settings.starts > 1 && !settings.stop_at_success;
}

std::string StartTask(const CalibrationSpec& spec, const std::string& request) {
  WireReader in(request);
  const std::vector<double> u0 = in.GetDoubles();
  StartResult r;
  try {
    CalibrationProblem problem(spec);  // its own books: the start's alone
    problem.KeepModelRuns();
    r.outcome = RunStart(problem, u0, /*polish=*/false, &r.log);
    r.records = problem.evaluations();
    r.runs = problem.model_runs();
  } catch (const std::exception& e) {  // the spec loaded on this process before: not expected
    r.outcome.termination = std::string("failure: ") + e.what();
  }
  return EncodeStart(r);
}

CalibrationRun RunCalibration(const CalibrationProblem& problem, Executor* starts_executor) {
  const auto start = std::chrono::steady_clock::now();
  const OptimizerSettings& settings = problem.spec().optimizer;
  CalibrationRun run;
  const int starts = IsGlobal(settings.method) ? 1 : settings.starts;
  const bool staged = settings.strategy == Strategy::kStaged;
  std::vector<std::vector<double>> design = DesignStarts(problem, starts, settings.seed, staged);
  // Only gaps free: the first start is the best of the one-gap-at-a-time screening (the cost
  // has a local minimum with every gap partly open, docs/calibration.md).
  if (FreesOnlyGaps(problem)) {
    run.gap_screening.push_back(ScreenGaps(problem, design[0], settings.envelope_hz));
    if (run.gap_screening[0].best_candidate >= 0) design[0] = run.gap_screening[0].start;
  }
  std::optional<std::vector<std::optional<StartResult>>> apart;  // the starts run elsewhere
  if (starts_executor && StartsRunApart(settings) && starts > 1)
    apart = MapStarts(*starts_executor, design);
  std::optional<FitAnalysis> best_analysis;  // of run.best, once computed
  // A start that ended inside the noise band and off the bounds but short of the minimum (the
  // Gauss-Newton check failed: typical of a derivative-free method stopping on its cost
  // tolerance) is polished: the next start continues from its end point, as it is (no
  // alignment), instead of the design's next point.
  bool polish = false;
  for (size_t k = 0; k < design.size(); ++k) {
    if (InterruptRequested()) break;
    const std::vector<double> u0 = polish ? run.best.u : design[k];
    if (polish)
      std::cerr << "calibrate: start " << k + 1 << " continues from start " << run.best_start + 1
                << "'s end point, which is inside the noise band but short of the minimum\n";
    StartLog log;
    log.polish = polish;
    SolverOutcome outcome;
    if (apart) {                 // run elsewhere: book it here as the serial loop would have
      if (!apart->at(k)) break;  // interrupted before it ran
      problem.Adopt(apart->at(k)->records, apart->at(k)->runs);
      outcome = std::move(apart->at(k)->outcome);
      log = std::move(apart->at(k)->log);
    } else {
      outcome = RunStart(problem, u0, polish, &log);
    }
    polish = false;
    if (!staged)
      log.stages.push_back({0.0, outcome.cost, outcome.evaluations, outcome.termination});
    outcome.start = u0;
    std::cerr << "calibrate: start " << run.starts.size() + 1 << "/" << starts << ": cost "
              << outcome.cost << " (" << outcome.termination << ")\n";
    // A start with no cost (its first point failed) never replaces one with a cost.
    const bool has_cost = std::isfinite(outcome.cost) && outcome.cost >= 0.0;
    const bool better = run.starts.empty() || (has_cost && !(outcome.cost >= run.best.cost));
    if (better) {
      run.best = outcome;
      run.best_start = static_cast<int>(run.starts.size());
      best_analysis.reset();
    }
    run.starts.push_back(std::move(outcome));
    run.start_logs.push_back(std::move(log));
    const int remaining = static_cast<int>(design.size() - run.starts.size());
    if (settings.stop_at_success && remaining > 0 && better && !InterruptRequested()) {
      best_analysis = AnalyzeFit(problem, run.best.u);
      polish = run.best.success && !best_analysis->converged && best_analysis->DescribesData();
      if (run.best.success && best_analysis->converged && best_analysis->DescribesData()) {
        run.starts_skipped = remaining;
        std::cerr << "calibrate: start " << run.starts.size() << " is a successful fit; the other "
                  << remaining << " start(s) are skipped (optimizer.stop_at_success)\n";
        break;
      }
    }
  }
  // The polish compares plain 0.5 |r|^2: not with a robust loss's cost.
  if (!run.gap_screening.empty() && !run.best.u.empty() && !InterruptRequested() &&
      settings.robust_loss == RobustLoss::kNone &&
      PolishHangingGap(problem, run.best.u, &run.best.cost))
    best_analysis.reset();
  if (!run.best.u.empty()) {
    run.analysis = best_analysis ? std::move(*best_analysis) : AnalyzeFit(problem, run.best.u);
    // The initial values reported are the winning start's.
    for (int j = 0; j < problem.num_parameters(); ++j)
      run.analysis.parameters[j].initial = problem.ToPhysical(j, run.best.start[j]);
    if (run.starts.size() > 1) DescribeSpread(problem, run);
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace wt::calib
