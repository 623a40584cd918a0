// The calibration driver: the spec's optimiser (Ceres or NLopt) from the initial point and, with
// optimizer.starts > 1, from further starts, keeping the best; then the fit analysis.
#pragma once

#include <string>
#include <vector>

#include "core/analysis.h"
#include "core/outcome.h"
#include "core/problem.h"

namespace wt::calib {

struct CalibrationRun {
  SolverOutcome best;
  std::vector<SolverOutcome> starts;  // one per start of the design
  FitAnalysis analysis;
  double wall_s = 0.0;
};

// Runs the spec's optimiser from the initial point and, with optimizer.starts > 1, from a
// Latin-hypercube design of further starts (seeded), keeping the best.
CalibrationRun RunCalibration(const CalibrationProblem& problem);

std::string MethodName(Method method);

}  // namespace wt::calib
