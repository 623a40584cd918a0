// Twin experiments: a synthetic measurement of the twin-short case with known parameters (the
// truth), fitted back through the library API (CalibrationProblem, RunCalibration, AnalyzeFit).
// Each test states its tolerances and why; each prints the truth, the fit, the errors, the
// standard errors, the number of evaluations and the wall time.
//
// The measurement (twin_support.h): rail acceleration at sleeper 8 (node 71) sampled at
// 25.6 kHz, white noise of 5 % of its RMS, a clock offset of 0.8 ms; 876 samples over the
// 0.035 s window around one impact. One simulation takes ~0.1 s.
//
// Runtime measured under ctest -j2 on a 2-core machine (threads = 2; 2026-12-18): Ceres 18 s,
// BOBYQA 29 s, DIRECT-L 20 s, unidentifiable 12 s; the synthetic data is written once per
// process. The specs use the default strategy (spec.h): the offset, where fitted, is aligned by
// the energy envelopes before the fit, and the starts stop at the first successful one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "calibration/twin_support.h"
#include "model/case_io.h"

namespace wt::calib::twin {
namespace {

// Recovery tolerances of the Ceres and BOBYQA twins: 3 % of the truth and 3 standard errors.
// 3 SE is the linearised 99.7 % interval: a fit outside it is biased or its SE is optimistic.
// The SEs are 0.03 % (offset) to 0.9 % (pad damping) of the values, and 3.1 % for the layer-1
// ballast stiffness, so for the ballast the 3 % bound is the tighter one (~1 SE). It holds
// because the least-squares estimate of this noise draw is +1.7 % (a fit to the noise-free trace
// returns the truth to 1e-8); an optimiser that stops short of the minimum fails it first.
constexpr double kTwinRelativeTolerance = 0.03;
constexpr double kTwinSeMultiple = 3.0;
// s2 = 2 cost / (m - n) with noise_sd equal to the true noise sd: a chi-square over m - n = 871
// degrees of freedom, so s2 = 1 +- sqrt(2 / 871) = 1 +- 0.048; 0.15 is 3 of those.
constexpr double kTwinS2Tolerance = 0.15;
// Lag-1 autocorrelation of white residuals: 0 +- 1 / sqrt(876) = 0 +- 0.034; 3 of those.
constexpr double kWhiteLag1 = 0.10;

// The four free model parameters of the twin (the fifth is the offset, started at 0), each
// started `off` from its truth (the damping below, the others above); the bounds are wide
// physical ranges, not a box around the truth.
std::vector<Free> FourModelParameters(double off = 0.3) {
  return {
      {kPadStiffness, kTruePadStiffness, (1 + off) * kTruePadStiffness, 50e6, 400e6},
      {kPadDamping, kTruePadDamping, (1 - off) * kTruePadDamping, 10e3, 200e3},
      {kBallastStiffness, kTrueBallastStiffness, (1 + off) * kTrueBallastStiffness, 50e6, 600e6},
      {kDepth, kTrueDepth, (1 + off) * kTrueDepth, 0.0003, 0.003}};
}
const Free kOffsetTruth{kOffset, kTrueOffset, 0.0, -0.002, 0.002};

std::vector<Free> WithOffset(std::vector<Free> free) {
  free.push_back(kOffsetTruth);
  return free;
}

OptimizerSettings Settings(Method method) {
  OptimizerSettings s;
  s.method = method;
  s.threads = 2;  // CI has 2 cores: the Jacobian's model columns two at a time
  s.seed = 1;
  return s;
}

// Ceres settings of the five- and six-parameter twins. relative_tolerance 1e-5 instead of the
// default 1e-6: near the minimum (cost ~432) it stops once a step gains less than 0.004 in the
// cost, where one standard error corresponds to 0.5, so the estimates are within ~0.1 SE of
// the minimum; the default spends ~25 more simulations on the last 1e-6 of the cost.
OptimizerSettings CeresSettings() {
  OptimizerSettings s = Settings(Method::kCeresLevenbergMarquardt);
  s.max_iterations = 40;    // converges in ~24
  s.max_evaluations = 400;  // ~190 needed
  s.relative_tolerance = 1e-5;
  return s;
}

void ExpectWellDetermined(const FitAnalysis& a) {
  for (const ParameterEstimate& e : a.parameters) {
    EXPECT_TRUE(e.well_determined) << e.name;
    EXPECT_FALSE(e.at_bound) << e.name;
  }
}

// The precondition of every twin: the truth is what the case file says, and the synthetic
// noise has the sd the specs divide by (876 samples: the sample sd is within 2.4 % (1 sigma)).
TEST(TwinSynth, TruthAndNoiseAreAsDeclared) {
  const Case c = LoadCase(kTwinCase.string());
  EXPECT_EQ(c.track.support.pad_stiffness, kTruePadStiffness);
  EXPECT_EQ(c.track.support.pad_damping, kTruePadDamping);
  EXPECT_EQ(c.track.support.ballast_stiffness.at(0), kTrueBallastStiffness);
  EXPECT_EQ(c.track.support.ballast_damping.at(3), kTrueBallastDamping3);
  EXPECT_EQ(c.wheel.defect.depth, kTrueDepth);
  const TwinData& d = Data();
  std::printf("[TwinSynth] %ld samples, noise sd %.6g m/s^2, sample sd of the noise %.6g\n",
              d.samples, d.noise_sd, d.measured_sd);
  // 0.035 s at 25.6 kHz, measured times shifted by the offset: t + 0.0008 <= 0.035.
  EXPECT_EQ(d.samples, 876);
  EXPECT_NEAR(d.measured_sd / d.noise_sd, 1.0, 0.1);  // 4 sigma
}

// (1) Gauss-Newton (Ceres Levenberg-Marquardt with our finite-difference Jacobian) on the
// five-parameter twin from 30 % off: every parameter within 3 % and 3 SE of the truth, s2
// near 1, white residuals, and no identifiability warning.
TEST(TwinRailAccelCeresLm, RecoversFiveParametersWithin3PercentAnd3Se) {
  const std::vector<Free> free = FourModelParameters();
  CalibrationProblem problem(TwinSpec("twin-ceres-lm", free, true, 0.0, CeresSettings()));
  ASSERT_EQ(problem.num_parameters(), 5);
  ASSERT_EQ(problem.num_residuals(), Data().samples);
  const CalibrationRun run = RunCalibration(problem);
  Report("TwinRailAccelCeresLm", problem, run, WithOffset(free));

  ASSERT_TRUE(run.best.success) << run.best.termination;
  ASSERT_TRUE(run.analysis.jacobian_ok);
  ExpectRecovered(run.analysis, WithOffset(free), kTwinRelativeTolerance, kTwinSeMultiple);
  EXPECT_NEAR(run.analysis.s2, 1.0, kTwinS2Tolerance) << "the noise model does not fit";
  EXPECT_LT(std::abs(run.analysis.residual_lag1_autocorrelation), kWhiteLag1);
  EXPECT_TRUE(run.analysis.warnings.empty())
      << "first warning: " << (run.analysis.warnings.empty() ? "" : run.analysis.warnings[0]);
  ExpectWellDetermined(run.analysis);
  EXPECT_EQ(problem.failures(), 0);
}

// (2) The same data with NLopt BOBYQA (derivative-free, one simulation at a time) from the
// same 30 % start: the same assertions on the four model parameters, whose SEs come from the
// same AnalyzeFit.
//
// The time offset is held at its true value. With it free, BOBYQA does not converge in a
// test's budget: its steps are scaled by the parameter ranges, and the offset's SE is 5e-5 of
// its +-2 ms range against 1e-2 for the ballast stiffness, so it crawls along the ballast
// direction once it has resolved the offset. Measured (best point; NLopt stopped on ftol_rel
// 1e-6 or the budget): from 30 % off, ballast stiffness +11.6 % after 400 evaluations, and the
// 3 % / 3 SE first met after 566 (~2 min); the same from 30 % off with the offset started at
// its truth, cost 563 (optimum 432) after 400; from 15 % off, the 3 % / 3 SE met after 328 on one
// trajectory, while another (noise_sd differing in the 7th digit) stopped on ftol at 397 with
// the ballast -5.6 %. With the offset held, BOBYQA reaches the least-squares minimum (the one
// Ceres finds) in 166-188 evaluations.
TEST(TwinRailAccelBobyqa, RecoversFourParametersWithin3PercentAnd3Se) {
  const std::vector<Free> free = FourModelParameters();
  OptimizerSettings settings = Settings(Method::kBobyqa);
  settings.max_evaluations = 400;
  CalibrationProblem problem(TwinSpec("twin-bobyqa", free, false, kTrueOffset, settings));
  ASSERT_EQ(problem.num_parameters(), 4);
  const CalibrationRun run = RunCalibration(problem);
  Report("TwinRailAccelBobyqa", problem, run, free);

  ASSERT_TRUE(run.best.success) << run.best.termination;
  ASSERT_TRUE(run.analysis.jacobian_ok);
  ExpectRecovered(run.analysis, free, kTwinRelativeTolerance, kTwinSeMultiple);
  EXPECT_NEAR(run.analysis.s2, 1.0, kTwinS2Tolerance);
  EXPECT_LT(std::abs(run.analysis.residual_lag1_autocorrelation), kWhiteLag1);
  EXPECT_TRUE(run.analysis.warnings.empty())
      << "first warning: " << (run.analysis.warnings.empty() ? "" : run.analysis.warnings[0]);
  ExpectWellDetermined(run.analysis);
  EXPECT_EQ(problem.failures(), 0);
}

// (3) A global method from a poor start on a two-parameter problem: pad stiffness and flat
// depth, the offset held at its truth and the other parameters at theirs. DIRECT-L samples the
// box by systematic trisection and ignores the start (twice and half the truth here), so the
// result cannot come from a local search that happened to start near the answer. The box is
// chosen so that its centre (190e6 N/m in log scale, 1.35 mm) is not the truth.
//
// Tolerances: 2 % of the truth, where the poor start is 100 % / 50 % off, and 4 SE. The SEs of
// this two-parameter fit are 0.55 % and 0.13 %; the noise draw alone puts the least-squares
// depth at ~2.8 SE from the truth (the same fit to the noise-free trace returns the truth to
// 1e-8), so 3 SE would leave DIRECT-L, which stops at its best sample rather than polishing it,
// only ~0.2 SE of room. s2 near 1: the best point is at the noise floor, not in a wrong basin.
// Measured: within 2 % after ~30 evaluations, within 1 % after ~45; 120 evaluations, ~25 s.
TEST(TwinGlobalFromPoorStart, DirectLRecoversPadStiffnessAndDepth) {
  const std::vector<Free> free = {
      {kPadStiffness, kTruePadStiffness, 2.0 * kTruePadStiffness, 60e6, 600e6},
      {kDepth, kTrueDepth, 0.5 * kTrueDepth, 0.0002, 0.0025}};
  OptimizerSettings settings = Settings(Method::kDirectL);
  settings.max_evaluations = 120;
  CalibrationProblem problem(TwinSpec("twin-global", free, false, kTrueOffset, settings));
  ASSERT_EQ(problem.num_parameters(), 2);
  const CalibrationRun run = RunCalibration(problem);
  Report("TwinGlobalFromPoorStart", problem, run, free);

  ASSERT_TRUE(run.best.success) << run.best.termination;
  ASSERT_TRUE(run.analysis.jacobian_ok);
  constexpr double kGlobalRelative = 0.02, kGlobalSeMultiple = 4.0;
  ExpectRecovered(run.analysis, free, kGlobalRelative, kGlobalSeMultiple);
  EXPECT_NEAR(run.analysis.s2, 1.0, kTwinS2Tolerance);
  ExpectWellDetermined(run.analysis);
  EXPECT_EQ(problem.failures(), 0);
}

// (4) The five-parameter twin plus a parameter the data cannot identify: the damping between
// the bottom ballast layer and the ground, three masses below the rail, seen through a 0.035 s
// window. The analysis must call it poorly determined (SE > 25 % of the value, and a warning
// naming it) instead of reporting a confident value; the identifiable five stay recovered.
TEST(TwinUnidentifiableParameterIsFlagged, DeepBallastDampingIsPoorlyDetermined) {
  std::vector<Free> free = FourModelParameters();
  free.push_back({kBallastDamping3, kTrueBallastDamping3, 1.3 * kTrueBallastDamping3, 5e3, 500e3});
  CalibrationProblem problem(TwinSpec("twin-unidentifiable", free, true, 0.0, CeresSettings()));
  ASSERT_EQ(problem.num_parameters(), 6);
  const CalibrationRun run = RunCalibration(problem);
  Report("TwinUnidentifiableParameterIsFlagged", problem, run, WithOffset(free));

  ASSERT_TRUE(run.analysis.jacobian_ok);
  const ParameterEstimate* deep = Find(run.analysis, kBallastDamping3);
  ASSERT_NE(deep, nullptr);
  EXPECT_FALSE(deep->well_determined);
  EXPECT_GT(deep->relative_error, 0.25);  // analysis.cc's threshold of "poorly determined"
  bool named = false;
  for (const std::string& w : run.analysis.warnings)
    named = named || (w.find(kBallastDamping3) != std::string::npos &&
                      w.find("poorly determined") != std::string::npos);
  EXPECT_TRUE(named) << "no 'poorly determined' warning names " << kBallastDamping3;
  // Its SE is honest: the truth lies within 3 SE of the value it ended at.
  EXPECT_LE(std::abs(deep->value - kTrueBallastDamping3), kTwinSeMultiple * deep->standard_error);
  // The five identifiable parameters: still within 3 % and 3 SE, and well determined.
  std::vector<Free> identifiable = WithOffset(FourModelParameters());
  ExpectRecovered(run.analysis, identifiable, kTwinRelativeTolerance, kTwinSeMultiple);
  for (const Free& f : identifiable) EXPECT_TRUE(Find(run.analysis, f.key)->well_determined);
}

}  // namespace
}  // namespace wt::calib::twin
