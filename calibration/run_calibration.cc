#include "run_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include "base/format.h"
#include "base/interrupt.h"
#include "ceres/ceres_solver.h"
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

// Latin-hypercube starts in optimiser coordinates; the first is the initial point.
std::vector<std::vector<double>> DesignStarts(const CalibrationProblem& problem, int starts,
                                              unsigned seed) {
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
    for (int j = 0; j < n; ++j) u[j] = columns[j][k];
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

}  // namespace

CalibrationRun RunCalibration(const CalibrationProblem& problem) {
  const auto start = std::chrono::steady_clock::now();
  const OptimizerSettings& settings = problem.spec().optimizer;
  CalibrationRun run;
  const int starts = IsGlobal(settings.method) ? 1 : settings.starts;
  for (const std::vector<double>& u0 : DesignStarts(problem, starts, settings.seed)) {
    if (InterruptRequested()) break;
    SolverOutcome outcome = IsCeres(settings.method) ? SolveWithCeres(problem, u0, settings)
                                                     : SolveWithNlopt(problem, u0, settings);
    outcome.start = u0;
    std::cerr << "calibrate: start " << run.starts.size() + 1 << "/" << starts << ": cost "
              << outcome.cost << " (" << outcome.termination << ")\n";
    if (run.starts.empty() || (std::isfinite(outcome.cost) && !(outcome.cost >= run.best.cost))) {
      run.best = outcome;
      run.best_start = static_cast<int>(run.starts.size());
    }
    run.starts.push_back(std::move(outcome));
  }
  if (!run.best.u.empty()) {
    run.analysis = AnalyzeFit(problem, run.best.u);
    // The initial values reported are the winning start's.
    for (int j = 0; j < problem.num_parameters(); ++j)
      run.analysis.parameters[j].initial = problem.ToPhysical(j, run.best.start[j]);
    if (run.starts.size() > 1) DescribeSpread(problem, run);
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace wt::calib
