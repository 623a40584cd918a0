// Twin experiment 5: the shipped spec data/calibration/paper-targets.toml fits the flat to the
// paper's reported figures: 61 g at m_bg1 (+-0.5 g) and impacts at 0.14 s and 0.32 s (+-5 ms).
#include <gtest/gtest.h>

#include <cmath>

#include "core/problem.h"
#include "core/spec.h"
#include "run_calibration.h"

namespace wt::calib {
namespace {

TEST(CalibrationPaperTargets, ReproducesThePapersFigures) {
  const CalibrationSpec spec = LoadCalibrationSpec(std::string(WHEELTRACK_SOURCE_DIR) +
                                                   "/data/calibration/paper-targets.toml");
  const CalibrationProblem problem(spec);
  const CalibrationRun run = RunCalibration(problem);
  ASSERT_TRUE(run.best.success) << run.best.termination;
  const RunSummary s = problem.SummaryAt(run.best.u);
  double accel = NAN;
  for (const MassPeak& m : s.accelerations)
    if (m.name == "contact_mass") accel = m.max_abs_accel / 9.81;
  constexpr double kAccelTolerance = 0.5;  // g, the requirement
  EXPECT_NEAR(accel, 61.0, kAccelTolerance);
  ASSERT_GE(s.impacts.size(), 2u);
  // 0.14 s and 0.32 s are 0.18 s apart, one revolution is 0.1866 s: the fit splits the
  // difference, ~3.3 ms each way, inside the 5 ms.
  constexpr double kTimeTolerance = 5e-3;  // s
  EXPECT_NEAR(s.impacts[0].time_s, 0.14, kTimeTolerance);
  EXPECT_NEAR(s.impacts[1].time_s, 0.32, kTimeTolerance);
  // Both parameters are determined (no identifiability warning for the depth).
  ASSERT_EQ(run.analysis.parameters.size(), 2u);
  EXPECT_TRUE(run.analysis.parameters[0].well_determined);
  std::printf(
      "paper targets: %.3f g, impacts %.4f s and %.4f s; depth %.4g m +- %.2g, angle "
      "%.4f rad +- %.2g; %zu simulations, %.1f s\n",
      accel, s.impacts[0].time_s, s.impacts[1].time_s, run.analysis.parameters[0].value,
      run.analysis.parameters[0].standard_error, run.analysis.parameters[1].value,
      run.analysis.parameters[1].standard_error, problem.evaluations().size(), run.wall_s);
}

}  // namespace
}  // namespace wt::calib
