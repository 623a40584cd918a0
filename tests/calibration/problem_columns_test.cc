// The Jacobian's model columns through a column executor (core/problem_columns.cc) against the
// problem's own threads: the same Jacobian bit for bit, and the coordinator's books (evaluation
// log, failures, simulation counts) those of the serial run. The executor's handler is a second
// problem built from the same spec, as another MPI rank holds one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "calibration/twin_support.h"
#include "core/problem.h"
#include "study/executor.h"

namespace wt::calib {
namespace {

// Two model parameters and the clock offset (a nuisance column, computed locally).
CalibrationSpec ColumnSpec() {
  const std::vector<twin::Free> free = {
      {twin::kPadStiffness, twin::kTruePadStiffness, 120e6, 60e6, 300e6},
      {twin::kDepth, twin::kTrueDepth, 0.0009, 0.0005, 0.002}};
  OptimizerSettings settings;
  settings.threads = 1;  // the serial run's log is then in column order
  return twin::TwinSpec("columns-test", free, true, 0.0, settings);
}

// Residuals and Jacobians at two points, the first one twice (its columns are then cached in the
// serial run), and the residuals at one of its column points (cached too).
struct ColumnRun {
  std::vector<std::vector<double>> residuals, jacobians;
};
ColumnRun Exercise(const CalibrationProblem& problem) {
  const int n = problem.num_parameters(), m = problem.num_residuals();
  const std::vector<double> a = problem.InitialPoint();
  std::vector<double> b = a;
  for (int j = 0; j < n; ++j) {
    const ParameterInfo& p = problem.parameters()[j];
    b[j] = p.lower + 0.37 * (p.upper - p.lower);
  }
  std::vector<double> column_point = a;
  column_point[0] += problem.spec().optimizer.fd_relative_step *
                     (problem.parameters()[0].upper - problem.parameters()[0].lower);
  ColumnRun trace;
  std::string error;
  for (const std::vector<double>* u : std::vector<const std::vector<double>*>{&a, &b, &a}) {
    std::vector<double> r(m), jacobian(static_cast<size_t>(m) * n);
    EXPECT_TRUE(problem.Residuals(*u, r, &error)) << error;
    EXPECT_TRUE(problem.Jacobian(*u, r, jacobian, &error)) << error;
    trace.residuals.push_back(r);
    trace.jacobians.push_back(jacobian);
  }
  std::vector<double> r(m);
  EXPECT_TRUE(problem.Residuals(column_point, r, &error)) << error;
  trace.residuals.push_back(r);
  return trace;
}

TEST(CalibrationProblemColumns, AnExecutorGivesTheSerialJacobianAndBooks) {
  const CalibrationProblem serial(ColumnSpec());
  const ColumnRun expected = Exercise(serial);

  CalibrationProblem coordinator(ColumnSpec());
  const CalibrationProblem worker(ColumnSpec());
  std::unique_ptr<Executor> executor = MakeThreadExecutor(
      [&worker](const std::string& request) { return worker.ColumnTask(request); }, 2);
  coordinator.SetColumnExecutor(executor.get());
  const ColumnRun got = Exercise(coordinator);

  // Bit for bit: EXPECT_EQ on doubles is exact.
  EXPECT_EQ(got.residuals, expected.residuals);
  EXPECT_EQ(got.jacobians, expected.jacobians);
  const std::vector<EvaluationRecord> want = serial.evaluations(), have = coordinator.evaluations();
  ASSERT_EQ(have.size(), want.size());
  for (size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(have[k].index, want[k].index);
    EXPECT_EQ(have[k].physical, want[k].physical) << "evaluation " << k;
    EXPECT_EQ(have[k].cost, want[k].cost) << "evaluation " << k;
    EXPECT_EQ(have[k].status, want[k].status) << "evaluation " << k;
    EXPECT_EQ(have[k].purpose, want[k].purpose) << "evaluation " << k;
  }
  EXPECT_EQ(coordinator.failures(), serial.failures());
  // 3 residual points run once each (the third is the first again, the column point is the first
  // Jacobian's) and 2 model columns at each of the 2 distinct points: 2 + 4 = 6, the columns of
  // the repeated point cached.
  EXPECT_EQ(serial.simulations(), 6);
  EXPECT_EQ(coordinator.simulations(), serial.simulations());
  EXPECT_EQ(coordinator.failed_simulations(), serial.failed_simulations());
  // The worker computed the 6 model columns and kept no books of its own (ColumnTask).
  EXPECT_EQ(worker.simulations(), 0);
  EXPECT_TRUE(worker.evaluations().empty());
}

}  // namespace
}  // namespace wt::calib
