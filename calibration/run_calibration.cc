#include "run_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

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
    std::cerr << "calibrate: start " << run.starts.size() + 1 << "/" << starts << ": cost "
              << outcome.cost << " (" << outcome.termination << ")\n";
    if (run.starts.empty() || (std::isfinite(outcome.cost) && !(outcome.cost >= run.best.cost)))
      run.best = outcome;
    run.starts.push_back(std::move(outcome));
  }
  if (!run.best.u.empty()) run.analysis = AnalyzeFit(problem, run.best.u);
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace wt::calib
