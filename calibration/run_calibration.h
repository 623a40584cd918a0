// The calibration driver: the spec's optimiser (Ceres or NLopt) from the initial point and, with
// optimizer.starts > 1, from further starts, keeping the best; then the fit analysis.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/analysis.h"
#include "core/hanging_sleeper.h"
#include "core/outcome.h"
#include "core/problem.h"

namespace wt::calib {

// The starts that reached the best minimum: cost within `cost_tolerance` of the best, and the
// range of each parameter's values (physical) across them.
struct StartSpread {
  double cost_tolerance = 0.0;
  std::vector<int> starts;  // 0-based indices into CalibrationRun::starts
  double cost_min = NAN, cost_max = NAN;
  std::vector<double> min, max;  // per parameter
};

// One stage of a start (Strategy::kStaged): a band-limited fit or the full band.
struct StageSummary {
  double band_hz = 0.0;  // 0: the full band
  double cost = NAN;     // at the stage's end, in its own (band-limited) residuals
  long evaluations = 0;
  std::string termination;
};

// What a start did before and during its optimisation.
struct StartLog {
  std::vector<OffsetAlignment> alignment;  // the offsets aligned at the start
  std::string alignment_error;             // when the start's simulation failed
  std::vector<StageSummary> stages;        // in order; the last is the full band
  bool polish = false;  // the start continued from the best start's end point (not aligned)
};

struct CalibrationRun {
  SolverOutcome best;
  int best_start = -1;  // index of `best` in starts
  // One per start of the design: start = the design's point (before alignment), u, cost and
  // termination of its full-band stage, evaluations and iterations of all its stages.
  std::vector<SolverOutcome> starts;
  std::vector<StartLog> start_logs;  // parallel to starts
  int starts_skipped = 0;            // after a successful start (optimizer.stop_at_success)
  FitAnalysis analysis;              // at best.u; parameters' initial = the winning start's
  StartSpread spread;                // with more than one start
  double wall_s = 0.0;
  // A spec that frees only support gaps (core/hanging_sleeper.h): the screening that chose the
  // first start (empty otherwise).
  std::vector<GapScreening> gap_screening;
  // Converged (the optimiser's outcome usable and the Gauss-Newton check passed) and the fit
  // describes the data (FitAnalysis::DescribesData): calibrate's exit 0.
  bool Successful() const { return best.success && analysis.converged && analysis.DescribesData(); }
};

// Runs the spec's optimiser from the initial point and, with optimizer.starts > 1, from a
// Latin-hypercube design of further starts (seeded; with the staged strategy the design spreads
// the model parameters and gains, and every start aligns its offsets), keeping the best; each
// start has its own budget of optimizer.max_evaluations, shared by its stages (each band stage
// at most a quarter of it). With optimizer.stop_at_success, the starts end once one is a
// successful fit (CalibrationRun::Successful); a start that only failed the convergence check
// is followed by one from its end point (StartLog::polish: no alignment, no band stages), which
// takes the place of the design's next point. With several starts, the spread of the
// best minima is computed and a distinct minimum close in cost to the best is a warning.
//
// With `starts` (an executor whose handler is StartTask, e.g. over MPI ranks) and
// StartsRunApart(settings), the starts run as its tasks, each on a fresh problem built from
// the same spec on whichever process takes it; the outcomes are then taken in start order as
// the serial loop takes them (the same best), and each start's evaluations and model runs are
// booked on `problem` as the serial run books them (CalibrationProblem::Adopt).
CalibrationRun RunCalibration(const CalibrationProblem& problem, Executor* starts = nullptr);
// True when the starts of a calibration are independent, so that running them apart cannot
// change the result: more than one start of a local method and no optimizer.stop_at_success
// (with it, whether the next start runs, and from where, depends on the previous one).
bool StartsRunApart(const OptimizerSettings& settings);
// The handler of the starts executor: one start (request of RunCalibration) on a fresh problem
// built from `spec`. Thread-safe; never throws for a failed simulation.
std::string StartTask(const CalibrationSpec& spec, const std::string& request);

std::string MethodName(Method method);

}  // namespace wt::calib
