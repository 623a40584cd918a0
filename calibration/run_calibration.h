// The calibration driver: the spec's optimiser (Ceres or NLopt) from the initial point and, with
// optimizer.starts > 1, from further starts, keeping the best; then the fit analysis.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/analysis.h"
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

struct CalibrationRun {
  SolverOutcome best;
  int best_start = -1;                // index of `best` in starts
  std::vector<SolverOutcome> starts;  // one per start of the design
  FitAnalysis analysis;               // at best.u; parameters' initial = the winning start's
  StartSpread spread;                 // with more than one start
  double wall_s = 0.0;
  // Converged (the optimiser's outcome usable and the Gauss-Newton check passed) and the fit
  // describes the data (FitAnalysis::DescribesData): calibrate's exit 0.
  bool Successful() const { return best.success && analysis.converged && analysis.DescribesData(); }
};

// Runs the spec's optimiser from the initial point and, with optimizer.starts > 1, from a
// Latin-hypercube design of further starts (seeded), keeping the best; each start has its own
// budget of optimizer.max_evaluations. With several starts, the spread of the best minima is
// computed and a distinct minimum close in cost to the best is a warning.
CalibrationRun RunCalibration(const CalibrationProblem& problem);

std::string MethodName(Method method);

}  // namespace wt::calib
