// RunCalibration's multi-start: each start has its own evaluation budget (optimizer.
// max_evaluations is per start), an exhausted budget says so, the initial values reported are
// the winning start's, and the spread of the starts that reached the best minimum is computed.
// The flat depth alone on the twin measurement (a few seconds).
#include "run_calibration.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "calibration/twin_support.h"

namespace wt::calib {
namespace {

CalibrationSpec DepthSpec(int starts, int max_evaluations, bool stop_at_success = false) {
  const std::vector<twin::Free> free = {{twin::kDepth, twin::kTrueDepth, 0.0013, 0.0005, 0.002}};
  OptimizerSettings settings;
  settings.threads = 2;
  settings.starts = starts;
  settings.max_evaluations = max_evaluations;
  settings.stop_at_success = stop_at_success;
  return twin::TwinSpec("run-calibration-test", free, false, twin::kTrueOffset, settings);
}

TEST(RunCalibrationBudget, EachStartHasItsOwnBudgetAndAnExhaustedOneSaysSo) {
  // Ceres checks the budget after each iteration (2 evaluations here: the point and one
  // Jacobian column), and this problem needs about 4 iterations from 30 % off: a budget of 3
  // ends every start on it. Shared by all starts, it used to leave start 2 one iteration.
  constexpr int kBudget = 3;
  const CalibrationProblem problem(DepthSpec(2, kBudget));
  const CalibrationRun run = RunCalibration(problem);
  ASSERT_EQ(run.starts.size(), 2u);
  for (const SolverOutcome& s : run.starts) {
    EXPECT_GE(s.evaluations, kBudget);
    EXPECT_EQ(s.termination,
              "evaluation budget of 3 exhausted (optimizer.max_evaluations, per start)");
  }
  EXPECT_GE(problem.evaluations().size(), 2u * kBudget);
}

TEST(RunCalibrationStarts, TheInitialValuesAreTheWinningStartsAndTheSpreadIsReported) {
  const CalibrationProblem problem(DepthSpec(3, 300));
  const CalibrationRun run = RunCalibration(problem);
  ASSERT_EQ(run.starts.size(), 3u);
  ASSERT_GE(run.best_start, 0);
  const SolverOutcome& winner = run.starts[run.best_start];
  EXPECT_EQ(winner.cost, run.best.cost);
  ASSERT_EQ(run.analysis.parameters.size(), 1u);
  EXPECT_EQ(run.analysis.parameters[0].initial, problem.ToPhysical(0, winner.start[0]));
  EXPECT_EQ(run.starts[0].start, problem.InitialPoint());  // the first start is the spec's
  // A one-parameter least-squares problem with one minimum in the bounds: every start reaches
  // it, within the spread's cost tolerance, and the depths agree to well within one SE.
  EXPECT_EQ(run.spread.starts.size(), 3u);
  const double se = run.analysis.parameters[0].standard_error;
  EXPECT_LT(run.spread.max[0] - run.spread.min[0], se);
  EXPECT_LE(run.spread.min[0], run.analysis.parameters[0].value);
  EXPECT_GE(run.spread.max[0], run.analysis.parameters[0].value);
  EXPECT_TRUE(run.Successful());
  for (const std::string& w : run.analysis.warnings)
    EXPECT_EQ(w.find("distinct minimum"), std::string::npos) << w;
}

// optimizer.stop_at_success (the default): the first start is a successful fit here (one
// minimum, the noise sd the true one), so the other two are not run, and the result is the
// one the first start of the full design gives.
TEST(RunCalibrationStarts, AfterASuccessfulStartTheOthersAreSkipped) {
  const CalibrationProblem problem(DepthSpec(3, 300, true));
  const CalibrationRun run = RunCalibration(problem);
  ASSERT_EQ(run.starts.size(), 1u);
  EXPECT_EQ(run.starts_skipped, 2);
  EXPECT_EQ(run.best_start, 0);
  EXPECT_TRUE(run.Successful());
  EXPECT_EQ(run.start_logs.size(), 1u);
}

}  // namespace
}  // namespace wt::calib
