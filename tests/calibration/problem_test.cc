// CalibrationProblem's evaluations edit typed fields of the case loaded at construction: the
// same case as writing the values as TOML text and loading it again, and no TOML work at all.
#include "core/problem.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "base/errors.h"
#include "base/schema.h"
#include "calibration/twin_support.h"
#include "model/case_io.h"
#include "post/filters.h"
#include "run_calibration.h"

namespace wt::calib {
namespace {

// Three model parameters of different kinds (a real, a real-list element, a defect value) and
// the clock offset: the twin set-up of twin_test.cc at a few points inside the bounds.
CalibrationSpec SmallSpec() {
  const std::vector<twin::Free> free = {
      {twin::kPadStiffness, twin::kTruePadStiffness, 120e6, 60e6, 300e6},
      {twin::kBallastStiffness, twin::kTrueBallastStiffness, 150e6, 60e6, 400e6},
      {twin::kDepth, twin::kTrueDepth, 0.0009, 0.0005, 0.002}};
  OptimizerSettings settings;
  settings.threads = 1;
  return twin::TwinSpec("problem-test", free, true, 0.0, settings);
}

std::vector<std::vector<double>> SomePoints(const CalibrationProblem& problem) {
  std::vector<std::vector<double>> points = {problem.InitialPoint()};
  for (double fraction : {0.1, 0.37, 0.9}) {
    std::vector<double> u;
    for (const ParameterInfo& p : problem.parameters())
      u.push_back(p.lower + fraction * (p.upper - p.lower));
    points.push_back(u);
  }
  return points;
}

TEST(CalibrationProblemCase, TypedEditsGiveTheCaseTheTomlPathGives) {
  const CalibrationProblem problem(SmallSpec());
  for (const std::vector<double>& u : SomePoints(problem)) {
    const Case typed = problem.CaseAt(u);
    const Case decoded = CaseFromToml(problem.CaseTableAt(u), problem.spec().base_case);
    // Shortest round-trip text of every field: equal text is equal bits.
    EXPECT_EQ(CaseToToml(typed), CaseToToml(decoded));
    EXPECT_EQ(typed.track.support.pad_stiffness, decoded.track.support.pad_stiffness);
    EXPECT_EQ(typed.track.support.ballast_stiffness, decoded.track.support.ballast_stiffness);
    EXPECT_EQ(typed.wheel.defect.depth, decoded.wheel.defect.depth);
    EXPECT_EQ(typed.track.support.pad_stiffness, problem.ToPhysical(0, u[0]));
  }
}

TEST(CalibrationProblemCase, EvaluationsDoNoTomlEncodingOrDecoding) {
  const CalibrationProblem problem(SmallSpec());
  const std::vector<std::vector<double>> points = SomePoints(problem);
  std::vector<double> r(problem.num_residuals());
  std::vector<double> jacobian(r.size() * problem.num_parameters());
  const long decodes = schema_stats().decodes, encodes = schema_stats().encodes;
  const long parses = schema_stats().parses;
  std::string error;
  for (size_t k = 0; k + 1 < points.size(); ++k)
    ASSERT_TRUE(problem.Residuals(points[k], r, &error)) << error;
  ASSERT_TRUE(problem.Jacobian(points[0], r, jacobian, &error)) << error;
  EXPECT_EQ(schema_stats().decodes, decodes);
  EXPECT_EQ(schema_stats().encodes, encodes);
  EXPECT_EQ(schema_stats().parses, parses);
  // The counters do count: the TOML path of the same case decodes it.
  CaseFromToml(problem.CaseTableAt(points[0]), problem.spec().base_case);
  EXPECT_GT(schema_stats().decodes, decodes);
}

TEST(CalibrationProblemCase, AnEditBreakingARuleFailsTheEvaluationWithTheRulesMessage) {
  // A flat depth at R/10 passes its own range (> 0) but not the wheel's rule.
  CalibrationSpec spec = SmallSpec();
  spec.parameters[2].upper = 0.06;
  const CalibrationProblem problem(spec);
  std::vector<double> u = problem.InitialPoint();
  u[2] = problem.ToScaled(2, 0.05);
  std::vector<double> r(problem.num_residuals());
  std::string error;
  EXPECT_FALSE(problem.Residuals(u, r, &error));
  EXPECT_NE(error.find("wheel.defect.depth"), std::string::npos) << error;
  EXPECT_NE(error.find("is not below R/10"), std::string::npos) << error;
}

// --- Checks at load: the traces against the simulated window, the channel locations --------

// The twin trace with `shift` added to its time column, written next to the twin data.
std::string ShiftedTrace(const std::string& name, double shift) {
  const Trace trace = ReadTraceCsv(twin::Data().trace.string());
  const twin::fs::path path = twin::Data().dir->path() / (name + ".csv");
  std::ofstream out(path);
  out.precision(17);
  out << "time [s]," << twin::kColumn << " [m/s^2]\n";
  const std::vector<double>& values = trace.Find(twin::kColumn)->values;
  for (size_t i = 0; i < trace.time.size(); ++i)
    out << trace.time[i] + shift << "," << values[i] << "\n";
  return path.string();
}

// The message of the InputError the construction throws ("" if none).
std::string LoadError(const CalibrationSpec& spec) {
  try {
    const CalibrationProblem problem(spec);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CalibrationProblemWindow, ATimeBaseStartingAt12Point3SecondsIsRejectedWithTheOffsetAdvice) {
  CalibrationSpec spec = SmallSpec();  // offset free within +-2 ms
  spec.traces[0].file = ShiftedTrace("late", 12.3);
  const std::string error = LoadError(spec);
  EXPECT_NE(error.find("late.csv"), std::string::npos) << error;
  EXPECT_NE(error.find(twin::kColumn), std::string::npos) << error;
  EXPECT_NE(error.find("lie entirely outside the simulated window [0, 0.035] s"), std::string::npos)
      << error;
  EXPECT_NE(error.find("offset to about -12.3"), std::string::npos) << error;

  // What the user sets: model time = measured time + offset, so offset = -12.3 s (+- 2 ms).
  for (ChannelMap& c : spec.traces[0].channels)
    c.offset = Nuisance{-12.3 + twin::kTrueOffset, -12.302, -12.298, true};
  EXPECT_EQ(LoadError(spec), "");
}

TEST(CalibrationProblemWindow, APartlyCoveredWindowIsCheckedAgainstTheThreshold) {
  // Shifted by 30 % of the 0.035 s window, less the offset's 2 ms reach: about 76 % covered at
  // best (the trace's own end depends on the synthetic offset).
  CalibrationSpec spec = SmallSpec();
  spec.traces[0].file = ShiftedTrace("partly", 0.3 * 0.035);
  const std::string error = LoadError(spec);
  EXPECT_NE(error.find("cover at most 7"), std::string::npos) << error;
  EXPECT_NE(error.find("below min_window_coverage = 90 %"), std::string::npos) << error;
  spec.min_window_coverage = 0.7;
  EXPECT_EQ(LoadError(spec), "");
}

TEST(CalibrationProblemLocations, RailChannelsBeyondTheRailAreRejected) {
  // twin-short: the paper's 31 sleepers, 10 elements per bay: rail nodes 1 to 301.
  CalibrationSpec spec = SmallSpec();
  spec.traces[0].channels[0].node = 302;
  EXPECT_NE(LoadError(spec).find("trace.channel.node: s8: node 302 is beyond the rail, which "
                                 "has nodes 1 to 301"),
            std::string::npos)
      << LoadError(spec);
  spec.traces[0].channels[0].node = 0;
  spec.traces[0].channels[0].position = 17.0;
  EXPECT_NE(LoadError(spec).find("trace.channel.position"), std::string::npos) << LoadError(spec);
}

// --- The contact zone follows a fitted flat length --------------------------------------------

CalibrationSpec FlatLengthSpec(double upper) {
  CalibrationSpec spec = SmallSpec();
  spec.parameters = {spec.parameters[2]};  // the depth
  FreeParameter length;
  length.key = "wheel.defect.length";
  length.initial = 0.08;  // twin-short's, inside its 0.06 m zone
  length.lower = 0.05;
  length.upper = upper;
  spec.parameters.push_back(length);
  return spec;
}

TEST(CalibrationProblemFlatLength, TheZoneWidensWithALongerFlatAndStaysOtherwise) {
  const CalibrationProblem problem(FlatLengthSpec(0.14));
  std::vector<double> u = problem.InitialPoint();
  EXPECT_EQ(problem.CaseAt(u).contact.zone_half_width, 0.06);  // covered: unchanged
  u[1] = 0.13;  // half of it, 0.065 m, is beyond the case's 0.06 m zone
  EXPECT_DOUBLE_EQ(problem.CaseAt(u).contact.zone_half_width, 1.05 * 0.065);
  std::vector<double> r(problem.num_residuals());
  std::string error;
  EXPECT_TRUE(problem.Residuals(u, r, &error)) << error;
}

TEST(CalibrationProblemFlatLength, AnUpperBoundNoZoneCanCoverIsRejectedAtLoad) {
  // 0.8 m asks for a 0.42 m zone: more beam elements than the contact solve takes.
  const std::string error = LoadError(FlatLengthSpec(0.8));
  EXPECT_NE(error.find("parameter[1].upper"), std::string::npos) << error;
  EXPECT_NE(error.find("needs contact.zone_half_width = 0.42"), std::string::npos) << error;
}

TEST(CalibrationProblemFlatLength, AnInitialLengthBeyondTheBaseZoneWidensItAtLoad) {
  // Starting at 0.13 m (half 0.065 m beyond the case's 0.06 m zone) is a start like any other,
  // not an error in the base case.
  CalibrationSpec spec = FlatLengthSpec(0.14);
  spec.parameters[1].initial = 0.13;
  const CalibrationProblem problem(spec);
  EXPECT_DOUBLE_EQ(problem.CaseAt(problem.InitialPoint()).contact.zone_half_width, 1.05 * 0.065);
}

// The band-limited residuals of a strategy stage are the full-band residuals low-passed at the
// band: the filter is linear, so LP((g sim - meas) / sd) = (g LP(sim) - LP(meas)) / sd, and the
// two computations agree to rounding (1e-9 of the residuals' scale).
TEST(CalibrationProblemBand, BandResidualsAreTheLowPassedFullBandResiduals) {
  const CalibrationProblem problem(SmallSpec());
  std::vector<double> u = problem.InitialPoint();
  u.back() = 0.0005;  // offset
  const int m = problem.num_residuals();
  std::vector<double> full(m), band(m), above(m);
  std::string error;
  ASSERT_TRUE(problem.Residuals(u, full, &error)) << error;
  ASSERT_TRUE(problem.Residuals(u, band, &error, "residual", 500.0)) << error;
  const std::vector<double> expected = LowPassZeroPhase(full, twin::kRateHz, 500.0);
  double scale = 0;
  for (double r : full) scale = std::max(scale, std::abs(r));
  for (int i = 0; i < m; ++i) ASSERT_NEAR(band[i], expected[i], 1e-9 * scale) << i;
  // A band at or above the channel's anti-alias cut-off (0.4 x 25.6 kHz) changes nothing.
  ASSERT_TRUE(problem.Residuals(u, above, &error, "residual", 0.4 * twin::kRateHz)) << error;
  EXPECT_EQ(above, full);
  EXPECT_DOUBLE_EQ(problem.max_channel_cutoff_hz(), 0.4 * twin::kRateHz);
}

// AlignOffsets finds the twin trace's clock offset (0.8 ms) from 0 at parameters 20 % off,
// within the envelope alignment's tolerance (alignment_test.cc: 0.15 ms).
TEST(CalibrationProblemAlignment, TheTwinOffsetIsFoundFromZero) {
  const CalibrationProblem problem(SmallSpec());
  std::string error;
  const std::vector<OffsetAlignment> a =
      problem.AlignOffsets(problem.InitialPoint(), 200.0, &error);
  ASSERT_EQ(a.size(), 1u) << error;
  EXPECT_EQ(a[0].name, "s8.offset");
  EXPECT_EQ(a[0].parameter, 3);
  EXPECT_EQ(a[0].from, 0.0);
  EXPECT_NEAR(a[0].offset, twin::kTrueOffset, 1.5e-4);
  EXPECT_GT(a[0].correlation, 0.8);
}

// --- Zero model parameters; traces longer than the window (issue 13) ---------------------

// The twin spec with no [[parameter]]: the offset alone free (the model at the case's values,
// which are the twin's truth), or nothing free at all.
CalibrationSpec OffsetOnlySpec(Method method, bool fit_offset) {
  OptimizerSettings settings;
  settings.method = method;
  settings.threads = 1;
  settings.starts = 1;
  return twin::TwinSpec("offset-only", {}, fit_offset, 0.0, settings);
}

// Offsets only: both kinds of optimiser run on the one offset (no Ceres abort on an empty
// parameter block) and find the twin's 0.8 ms. The model never changes, so this is one run.
TEST(CalibrationProblemZeroParameters, OffsetsOnlyRunWithCeresAndBobyqa) {
  for (const Method method : {Method::kCeresLevenbergMarquardt, Method::kBobyqa}) {
    const CalibrationProblem problem(OffsetOnlySpec(method, true));
    ASSERT_EQ(problem.num_parameters(), 1);
    const CalibrationRun run = RunCalibration(problem);
    ASSERT_EQ(run.best.u.size(), 1u) << MethodName(method);
    const double offset = problem.ToPhysical(0, run.best.u[0]);
    std::printf("[OffsetsOnly] %s: offset %.4g s (truth %g), cost %.6g, %s\n",
                MethodName(method).c_str(), offset, twin::kTrueOffset, run.best.cost,
                run.best.termination.c_str());
    // The noise (5 % of the RMS) moves the minimum by well under a microsecond; 5 us is a
    // tenth of a sample period.
    EXPECT_NEAR(offset, twin::kTrueOffset, 5e-6) << MethodName(method);
    EXPECT_EQ(problem.simulations(), 1) << "the model is run once, then cached";
  }
}

// Nothing free in a spec built in code (LoadCalibrationSpec refuses it in a file): the
// problem refuses it too, before an optimiser sees zero variables.
TEST(CalibrationProblemZeroParameters, NothingFreeIsAnInputError) {
  try {
    const CalibrationProblem problem(OffsetOnlySpec(Method::kCeresLevenbergMarquardt, false));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "parameter");
    EXPECT_NE(std::string(e.reason()).find("nothing to fit"), std::string::npos) << e.what();
  }
}

// The twin trace with `extra_s` more seconds of samples at its rate after its end (the
// values repeated from the start), written next to it.
std::string LongerTwinTrace(const std::string& name, double extra_s) {
  namespace fs = std::filesystem;
  const Trace trace = ReadTraceCsv(twin::Data().trace.string());
  const fs::path path = twin::Data().dir->path() / (name + ".csv");
  std::FILE* out = std::fopen(path.c_str(), "w");
  std::fprintf(out, "time [s],s8 [m/s^2]\n");
  const std::vector<double>& v = trace.channels[0].values;
  const long rows = static_cast<long>(trace.time.size() + extra_s * twin::kRateHz);
  for (long i = 0; i < rows; ++i)
    std::fprintf(out, "%.17g,%.17g\n", i / twin::kRateHz, v[static_cast<size_t>(i) % v.size()]);
  std::fclose(out);
  return path.string();
}

// A trace ten times longer than the simulated window: the samples out of reach at every
// allowed offset (here beyond 0.035 + 0.002 s) are dropped at load with a one-line
// warning, so the fit and fitted_*.csv hold only the samples in reach (once a 247 MB trace
// took 1.8 GB and wrote a 220 MB fitted CSV).
TEST(CalibrationProblemLongTrace, SamplesOutOfReachAreDroppedWithAWarning) {
  CalibrationSpec spec = OffsetOnlySpec(Method::kCeresLevenbergMarquardt, true);
  spec.traces[0].file = LongerTwinTrace("ten-times", 0.315);
  const Trace full = ReadTraceCsv(spec.traces[0].file);
  const double reach = 0.035 + 0.002;  // the window's end minus the lowest offset
  long in_reach = 0;
  for (double t : full.time) in_reach += t <= reach;
  testing::internal::CaptureStderr();
  const CalibrationProblem problem(spec);
  const std::string warning = testing::internal::GetCapturedStderr();
  std::printf("[LongTrace] %s", warning.c_str());
  EXPECT_EQ(problem.num_residuals(), in_reach);
  EXPECT_LT(4 * in_reach, static_cast<long>(full.time.size()));
  EXPECT_EQ(warning, "wheeltrack: warning: " + spec.traces[0].file +
                         ": s8: " + std::to_string(full.time.size() - in_reach) + " of " +
                         std::to_string(full.time.size()) +
                         " samples lie outside the simulated window [0, 0.035] s at every offset "
                         "in [-0.002, 0.002] s; only the " +
                         std::to_string(in_reach) +
                         " in reach are fitted (and written to fitted_s8.csv)\n");
  // The twin's own trace (all in reach) keeps every sample, silently.
  testing::internal::CaptureStderr();
  const CalibrationProblem twin(OffsetOnlySpec(Method::kCeresLevenbergMarquardt, true));
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(twin.num_residuals(), twin::Data().samples);
}

// Samples either side of the window but none inside it at any allowed offset (a sparse
// trace from -1 s to 1 s covers the window, yet has nothing to compare): refused.
TEST(CalibrationProblemLongTrace, NoSampleInReachIsAnInputError) {
  CalibrationSpec spec = OffsetOnlySpec(Method::kCeresLevenbergMarquardt, true);
  const std::filesystem::path path = twin::Data().dir->path() / "sparse.csv";
  { std::ofstream(path) << "time [s],s8 [m/s^2]\n-1,0\n1,0\n"; }
  spec.traces[0].file = path.string();
  try {
    const CalibrationProblem problem(spec);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path.string());
    EXPECT_EQ(e.where(), "s8");
    EXPECT_NE(std::string(e.reason()).find("fewer than 2 remain to fit"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wt::calib
