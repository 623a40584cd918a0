// AnalyzeFit's verdicts on whether a fit describes the data: the chi-squared band of s^2 (its
// quantiles against an independent computation of the chi-squared distribution), the noise test
// on the twin measurement with the right, a too small and a too large noise sd, the weight-only
// case, and a parameter on a bound with and without allow_at_bound. No optimisation: each
// analysis is at a fixed point (2 + n simulations of twin-short).
#include "core/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "calibration/twin_support.h"

namespace wt::calib {
namespace {

// The regularized lower incomplete gamma P(a, x) by its power series (converges for every x;
// fine for the a <= 1000 used here): the chi-squared CDF is P(nu/2, x/2).
double RegularizedLowerGamma(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int k = 1; term > 1e-17 * sum; ++k) {
    term *= x / (a + k);
    sum += term;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * sum;
}

double ChiSquaredCdf(double x, int dof) { return RegularizedLowerGamma(0.5 * dof, 0.5 * x); }

TEST(NormalQuantile, MatchesTabulatedValues) {
  // Tabulated to 15 digits; bisection on erfc resolves ~1e-15 of the value.
  constexpr double kTabulatedDigits = 1e-12;
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, kTabulatedDigits);
  EXPECT_NEAR(NormalQuantile(0.0005), -3.290526731491926, kTabulatedDigits);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, kTabulatedDigits);
}

TEST(ChiSquaredQuantile, WilsonHilfertyTailsAgreeWithTheExactDistribution) {
  // The exact CDF at the approximate quantile against the nominal tail probability, at the
  // 99.9 % band's tails (5e-4 each side). Wilson-Hilferty's tail error shrinks with nu: measured
  // 8.5 % of the tail probability at nu = 30 (lower tail), 2.1 % at 100, 0.1 % at 1994.
  struct Case {
    int dof;
    double relative;  // allowed error of the tail probability
  };
  for (const Case& c : {Case{30, 0.10}, Case{100, 0.03}, Case{1994, 0.005}}) {
    SCOPED_TRACE(c.dof);
    constexpr double kTail = 5e-4;
    const double lower = ChiSquaredQuantile(kTail, c.dof);
    const double upper = ChiSquaredQuantile(1 - kTail, c.dof);
    EXPECT_NEAR(ChiSquaredCdf(lower, c.dof), kTail, c.relative * kTail);
    EXPECT_NEAR(1 - ChiSquaredCdf(upper, c.dof), kTail, c.relative * kTail);
    EXPECT_LT(lower, c.dof);
    EXPECT_GT(upper, c.dof);
  }
}

// The flat depth free, the offset held at its truth; AnalyzeAtTruth evaluates at the spec's
// initial point (the truth unless a test moves it).
CalibrationSpec DepthSpec(double noise_sd_factor) {
  const std::vector<twin::Free> free = {
      {twin::kDepth, twin::kTrueDepth, twin::kTrueDepth, 0.0005, 0.002}};
  OptimizerSettings settings;
  settings.threads = 2;
  CalibrationSpec spec = twin::TwinSpec("analysis-test", free, false, twin::kTrueOffset, settings);
  spec.traces[0].channels[0].noise_sd *= noise_sd_factor;
  return spec;
}

FitAnalysis AnalyzeAtTruth(const CalibrationSpec& spec) {
  const CalibrationProblem problem(spec);
  return AnalyzeFit(problem, problem.InitialPoint());
}

bool HasWarning(const FitAnalysis& a, const std::string& part) {
  for (const std::string& w : a.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

TEST(FitAnalysisNoiseTest, TheTrueNoiseSdIsInsideTheBand) {
  const FitAnalysis a = AnalyzeAtTruth(DepthSpec(1.0));
  ASSERT_TRUE(a.noise.applied) << a.noise.not_applied;
  EXPECT_EQ(a.noise.degrees_of_freedom, twin::Data().samples - 1);
  // At the truth s^2 is the sample variance of the noise over the sd: 1 within the band.
  EXPECT_GT(a.noise.s2, a.noise.lower);
  EXPECT_LT(a.noise.s2, a.noise.upper);
  EXPECT_TRUE(a.DescribesData());
  EXPECT_FALSE(HasWarning(a, "s^2 ="));
}

TEST(FitAnalysisNoiseTest, ANoiseSdThreeTimesTooSmallIsFlaggedAndFails) {
  const FitAnalysis a = AnalyzeAtTruth(DepthSpec(1.0 / 3.0));
  ASSERT_TRUE(a.noise.applied);
  // s^2 scales with 1/sd^2: about 9. Sample variance of ~900 noise values: +-5 % (1 sd).
  constexpr double kSampleVariance = 0.15;
  EXPECT_NEAR(a.noise.s2, 9.0, 9.0 * kSampleVariance);
  EXPECT_TRUE(a.noise.above);
  EXPECT_FALSE(a.DescribesData());
  EXPECT_TRUE(HasWarning(a, "above the 99.9 % band")) << testing::PrintToString(a.warnings);
  EXPECT_TRUE(
      HasWarning(a, "the model does not describe the data, or the noise sd is understated"));
}

TEST(FitAnalysisNoiseTest, ANoiseSdThreeTimesTooLargeWarnsButDoesNotFail) {
  const FitAnalysis a = AnalyzeAtTruth(DepthSpec(3.0));
  ASSERT_TRUE(a.noise.applied);
  EXPECT_TRUE(a.noise.below);
  EXPECT_TRUE(a.DescribesData());
  EXPECT_TRUE(HasWarning(a, "overstated")) << testing::PrintToString(a.warnings);
}

TEST(FitAnalysisNoiseTest, WithAWeightOnlyTheTestIsNotAppliedAndSaysSo) {
  CalibrationSpec spec = DepthSpec(1.0);
  spec.traces[0].channels[0].noise_sd = 0.0;
  spec.traces[0].channels[0].weight = 0.1;
  const FitAnalysis a = AnalyzeAtTruth(spec);
  EXPECT_FALSE(a.noise.applied);
  EXPECT_TRUE(a.DescribesData());
  EXPECT_TRUE(HasWarning(a, "was not applied")) << testing::PrintToString(a.warnings);
  EXPECT_TRUE(HasWarning(a, "s8"));
}

TEST(FitAnalysisBounds, AParameterOnABoundFailsUnlessAllowed) {
  CalibrationSpec spec = DepthSpec(1.0);
  spec.parameters[0].upper = twin::kTrueDepth;  // the truth is the upper bound
  FitAnalysis a = AnalyzeAtTruth(spec);
  ASSERT_EQ(a.parameters.size(), 1u);
  EXPECT_TRUE(a.parameters[0].at_bound);
  EXPECT_FALSE(a.bounds_ok);
  EXPECT_FALSE(a.DescribesData());
  EXPECT_TRUE(HasWarning(a, "wheel.defect.depth = 0.001 ended at its upper bound"))
      << testing::PrintToString(a.warnings);

  spec.parameters[0].allow_at_bound = true;
  a = AnalyzeAtTruth(spec);
  EXPECT_TRUE(a.parameters[0].at_bound);
  EXPECT_TRUE(a.bounds_ok);
  EXPECT_TRUE(a.DescribesData());
  EXPECT_TRUE(HasWarning(a, "allow_at_bound is set"));
}

TEST(FitAnalysisConvergence, ANoiseFreeExactFitIsConverged) {
  // The clean trace at the truth: s^2 ~ 0 and standard errors ~ 0; the Gauss-Newton step is
  // below the finite-difference resolution, which is convergence.
  CalibrationSpec spec = DepthSpec(1.0);
  spec.traces[0].file = twin::Data().clean.string();
  const FitAnalysis a = AnalyzeAtTruth(spec);
  EXPECT_TRUE(a.converged) << testing::PrintToString(a.warnings);
  EXPECT_TRUE(a.noise.below);
  EXPECT_TRUE(a.DescribesData());
}

TEST(FitAnalysisConvergence, TheAdviceFitsTheMethodUsed) {
  // 30 % off the truth: far from the minimum, whatever the method.
  CalibrationSpec spec = DepthSpec(1.0);
  spec.parameters[0].initial = 1.3 * twin::kTrueDepth;
  const FitAnalysis ceres = AnalyzeAtTruth(spec);  // the spec's initial point
  EXPECT_FALSE(ceres.converged);
  EXPECT_TRUE(HasWarning(ceres, "the fit has not converged"));
  EXPECT_TRUE(HasWarning(ceres, "optimizer.starts"));
  EXPECT_FALSE(HasWarning(ceres, "use ceres_lm")) << testing::PrintToString(ceres.warnings);
  spec.optimizer.method = Method::kBobyqa;
  const FitAnalysis bobyqa = AnalyzeAtTruth(spec);
  EXPECT_TRUE(HasWarning(bobyqa, "use ceres_lm")) << testing::PrintToString(bobyqa.warnings);
}

}  // namespace
}  // namespace wt::calib
