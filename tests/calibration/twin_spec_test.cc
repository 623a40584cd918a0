// The shipped twin spec data/calibration/twin-rail-accel.toml and its trace: the trace is what
// the synth command in the spec's comments writes, the spec starts where twin_test.cc's
// five-parameter Ceres twin starts, and it recovers the truth (twin_support.h).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "calibration/twin_support.h"

namespace wt::calib::twin {
namespace {

const fs::path kSpec = fs::path(WHEELTRACK_SOURCE_DIR) / "data/calibration/twin-rail-accel.toml";
const fs::path kTrace = fs::path(WHEELTRACK_SOURCE_DIR) / "data/calibration/twin-rail-accel.csv";

// twin_test.cc's FourModelParameters(): truth, start (30 % off: the damping below, the others
// above) and bounds.
std::vector<Free> TwinFree() {
  return {{kPadStiffness, kTruePadStiffness, 1.3 * kTruePadStiffness, 50e6, 400e6},
          {kPadDamping, kTruePadDamping, 0.7 * kTruePadDamping, 10e3, 200e3},
          {kBallastStiffness, kTrueBallastStiffness, 1.3 * kTrueBallastStiffness, 50e6, 600e6},
          {kDepth, kTrueDepth, 1.3 * kTrueDepth, 0.0003, 0.003}};
}

// The arguments of the `wheeltrack synth` command quoted in the spec's comments ("#   wheeltrack
// synth ..." and its continuation lines ending in '\'), without the program name.
std::vector<std::string> StatedSynthArguments() {
  std::istringstream in(cli_test::ReadFile(kSpec));
  std::string line, command;
  bool inside = false;
  while (std::getline(in, line)) {
    const size_t at = line.find("wheeltrack synth ");
    if (!inside && (line.rfind("#", 0) != 0 || at == std::string::npos)) continue;
    std::string text =
        inside ? line.substr(1) : line.substr(at + std::string("wheeltrack ").size());
    inside = !text.empty() && text.back() == '\\';
    if (inside) text.pop_back();
    command += " " + text;
    if (!inside) break;
  }
  std::vector<std::string> args;
  std::istringstream words(command);
  for (std::string word; words >> word;) args.push_back(word);
  return args;
}

// The trace's 9 significant digits (io/trace_csv.h): a regenerated sample may differ from the
// shipped one by one unit in the 9th digit where the simulation's last bits round the other way
// (another BLAS or compiler), i.e. by at most 1e-8 of its value (or of the channel's RMS near a
// zero crossing, where the digits are those of a smaller number).
constexpr double kNineDigits = 1e-8;

TEST(TwinSpec, ShippedTraceIsWhatTheStatedSynthCommandWrites) {
  std::vector<std::string> args = StatedSynthArguments();
  ASSERT_GE(args.size(), 4u);
  ASSERT_EQ(args[0], "synth");
  cli_test::ScratchDir scratch("twin-spec-synth");
  const fs::path regenerated = scratch.path() / "trace.csv";
  bool out_replaced = false;
  for (size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--out") {
      EXPECT_EQ(args[i + 1], "data/calibration/twin-rail-accel.csv");  // the shipped file
      args[i + 1] = regenerated.string();
      out_replaced = true;
    }
  }
  ASSERT_TRUE(out_replaced) << "the stated command has no --out";
  const cli_test::RunResult run =
      cli_test::RunWheeltrack(args, fs::path(WHEELTRACK_SOURCE_DIR));  // paths as stated
  ASSERT_EQ(run.exit_code, 0) << run.err;

  const Trace shipped = ReadTraceCsv(kTrace.string()), fresh = ReadTraceCsv(regenerated.string());
  ASSERT_EQ(shipped.time.size(), fresh.time.size());
  EXPECT_EQ(shipped.time.size(), 876u);  // twin_test.cc's count
  for (size_t i = 0; i < shipped.time.size(); ++i)
    ASSERT_NEAR(shipped.time[i], fresh.time[i], kNineDigits * std::abs(shipped.time[i])) << i;
  const TraceChannel* a = shipped.Find(kColumn);
  const TraceChannel* b = fresh.Find(kColumn);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(a->unit, "m/s^2");
  const double rms = Rms(a->values);
  for (size_t i = 0; i < a->values.size(); ++i)
    ASSERT_NEAR(a->values[i], b->values[i], kNineDigits * std::max(std::abs(a->values[i]), rms))
        << "sample " << i;
}

// The twin of twin_test.cc (TwinRailAccelCeresLm): the same free parameters, starts, bounds,
// trace channel and Ceres settings, so that the shipped spec is that experiment.
TEST(TwinSpec, SpecIsTheFiveParameterCeresTwin) {
  const CalibrationSpec spec = LoadCalibrationSpec(kSpec.string());
  const std::vector<Free> expected = TwinFree();
  ASSERT_EQ(spec.parameters.size(), expected.size());
  constexpr double kWritten = 1e-12;  // decimal text of the same numbers
  for (size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE(expected[i].key);
    EXPECT_EQ(spec.parameters[i].key, expected[i].key);
    EXPECT_NEAR(spec.parameters[i].initial, expected[i].initial, kWritten * expected[i].initial);
    EXPECT_EQ(spec.parameters[i].lower, expected[i].lower);
    EXPECT_EQ(spec.parameters[i].upper, expected[i].upper);
  }
  ASSERT_EQ(spec.traces.size(), 1u);
  ASSERT_EQ(spec.traces[0].channels.size(), 1u);
  const ChannelMap& channel = spec.traces[0].channels[0];
  EXPECT_EQ(channel.column, kColumn);
  EXPECT_EQ(channel.node, kNode);
  EXPECT_TRUE(channel.offset.fit);
  EXPECT_EQ(channel.offset.initial, 0.0);
  EXPECT_EQ(channel.offset.lower, -0.002);
  EXPECT_EQ(channel.offset.upper, 0.002);
  // noise_sd = 5 % of the clean trace's RMS, as synth printed it (6 digits).
  EXPECT_NEAR(channel.noise_sd, Data().noise_sd, 1e-5 * Data().noise_sd);
  const OptimizerSettings& o = spec.optimizer;
  EXPECT_EQ(o.method, Method::kCeresLevenbergMarquardt);
  EXPECT_EQ(o.max_iterations, 40);
  EXPECT_EQ(o.max_evaluations, 400);
  EXPECT_EQ(o.relative_tolerance, 1e-5);
  EXPECT_EQ(o.seed, 1);
  EXPECT_EQ(o.threads, 2);
}

// The shipped spec, fitted as `wheeltrack calibrate` fits it: every parameter within 3 % and
// 3 SE of the truth (twin_test.cc's kRelativeTolerance and kSeMultiple, and their reasons).
// Measured: 43 evaluations, 31 simulations; 2.6-4 s Release on 2 cores (threads = 2), 5.9 s with
// a build alongside.
TEST(TwinSpec, ShippedSpecRecoversTheTruth) {
  constexpr double kRelativeTolerance = 0.03, kSeMultiple = 3.0;
  CalibrationProblem problem(LoadCalibrationSpec(kSpec.string()));
  const CalibrationRun run = RunCalibration(problem);
  std::vector<Free> truths = TwinFree();
  truths.push_back({kOffset, kTrueOffset, 0.0, -0.002, 0.002});
  Report("TwinSpec", problem, run, truths);
  EXPECT_TRUE(run.Successful()) << run.best.termination;
  ExpectRecovered(run.analysis, truths, kRelativeTolerance, kSeMultiple);
}

}  // namespace
}  // namespace wt::calib::twin
