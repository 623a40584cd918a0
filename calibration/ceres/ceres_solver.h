// Ceres Solver adapter: Levenberg-Marquardt or dogleg on r(u), with bounds, an optional robust
// loss on the trace residuals, and the Jacobian from CalibrationProblem::Jacobian (parallel,
// bound-aware finite differences), not Ceres's numeric differentiation.
#pragma once

#include <span>

#include "core/outcome.h"
#include "core/problem.h"

namespace wt::calib {

// A failed simulation makes the cost function return false: Ceres rejects the step and shrinks
// the trust region. Ctrl-C ends the solve with the best point so far ("interrupted").
// band_hz > 0: the band-limited residuals of a strategy stage (CalibrationProblem::Residuals).
SolverOutcome SolveWithCeres(const CalibrationProblem& problem, std::span<const double> u0,
                             const OptimizerSettings& settings, double band_hz = 0.0);

}  // namespace wt::calib
