// wheeltrack bench end to end on a short paper case: one JSON object with every key of issue 3,
// figures that are consistent with each other, and the two solvers in agreement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cli/cli_test_support.h"

namespace wt::cli_test {
namespace {

// RMS(eval - direct) / RMS(direct) of a calibration evaluation's sensors, the modal solver under
// the eval settings against the direct one, on the first 10 ms of the paper case: no impact
// yet, the accelerations are the quiet response to the moving wheel (docs/performance.md,
// "Quiet runs"), where the modes above modal_cutoff_hz weigh most. Measured 0.045 (rail node
// 71) and 0.015 (wheelset); on twin-short's 35 ms with its impact 0.0022 and 0.0001. Twice the
// quiet figure: a wrong channel, filter, time base or parameter set gives differences of order 1.
constexpr double kEvalRelRmsTolerance = 0.10;

// The eval_* keys of issue 16 on the short paper case: timings that are positive and
// consistent, the settings echoed, and the evaluation's sensors close to the direct solver's.
void ExpectEvaluationKeys(const Json& bench) {
  for (const char* key : {"eval_s", "eval_setup_s", "eval_ratio", "eval_max_rel_rms"}) {
    ASSERT_TRUE(bench.Has(key)) << key;
    ASSERT_EQ(bench[key].kind, Json::Kind::kNumber) << key;
  }
  const double printed = 1e-5;  // 6 significant digits
  EXPECT_GT(bench["eval_s"].number, 0.0);
  EXPECT_GT(bench["eval_setup_s"].number, 0.0);
  EXPECT_LE(bench["eval_setup_s"].number, bench["eval_s"].number * (1 + printed));
  EXPECT_NEAR(bench["eval_ratio"].number, bench["direct_s"].number / bench["eval_s"].number,
              printed * bench["eval_ratio"].number);
  EXPECT_FALSE(bench.Has("eval_note")) << bench["eval_note"].string;
  std::vector<std::string> settings;
  for (const Json& s : bench["eval_settings"].array) settings.push_back(s.string);
  EXPECT_EQ(settings, (std::vector<std::string>{"integration.solver=modal",
                                                "integration.modal_basis_reuse=true",
                                                "integration.max_step_factor=1"}));
  const Json& per_channel = bench["eval_rel_rms"];
  ASSERT_EQ(per_channel.object.size(), 2u);
  double max_rel_rms = 0.0;
  for (const char* id : {"rail_accel:node=71", "mass_accel:wheelset"}) {
    ASSERT_TRUE(per_channel.Has(id)) << id;
    EXPECT_TRUE(std::isfinite(per_channel[id].number)) << id;
    EXPECT_GE(per_channel[id].number, 0.0) << id;
    max_rel_rms = std::max(max_rel_rms, per_channel[id].number);
  }
  EXPECT_EQ(bench["eval_max_rel_rms"].number, max_rel_rms);
  EXPECT_LT(max_rel_rms, kEvalRelRmsTolerance);
}

TEST(CliBench, PrintsOneJsonObjectWithTheIssueKeys) {
  ScratchDir scratch("bench");
  // --eval-set replaces the default max_step_factor (16) and keeps the other two settings.
  const RunResult result = RunWheeltrack(
      {"bench", kPaperCase.string(), "--set", "simulation.duration=0.01", "--repeat", "1",
       "--no-throughput", "--quiet", "--eval-set", "integration.max_step_factor=1"},
      scratch.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");  // --quiet
  ASSERT_EQ(Lines(result.out).size(), 1u) << result.out;
  const Json bench = Json::Parse(result.out);
  for (const char* key :
       {"direct_s", "fast_s", "fast_setup_s", "fast_changed_s", "ratio", "receptance_400_ms"}) {
    ASSERT_TRUE(bench.Has(key)) << key;
    EXPECT_GT(bench[key].number, 0.0) << key;
  }
  // The ratio is direct_s / fast_s of the same run (printed to 6 digits).
  EXPECT_NEAR(bench["ratio"].number, bench["direct_s"].number / bench["fast_s"].number,
              1e-5 * bench["ratio"].number);
  EXPECT_EQ(bench["steps"].number, 2000);
  EXPECT_EQ(bench["dofs"].number, 730);
  // --no-throughput: the throughput is not measured.
  for (const char* key : {"threads_speedup", "threads_speedup_setup", "threads_speedup_run"}) {
    ASSERT_TRUE(bench.Has(key)) << key;
    EXPECT_EQ(bench[key].kind, Json::Kind::kNull) << key;
  }
  // Contact force and penetration agree within issue 3's 0.1 % on the first 10 ms too. The
  // accelerations are not asserted here: before the first impact they are ~0.1 m/s^2, and a
  // relative deviation of so small a signal says little (docs/performance.md, "Quiet runs");
  // tests/model/solver_agreement_test.cc asserts them on whole runs.
  const Json& deviation = bench["max_rel_dev"];
  for (const char* key : {"contact_force", "penetration"})
    EXPECT_LT(deviation[key].number, 1e-3) << key;
  for (const char* key : {"vehicle_accel", "rail_accel_lp5k"}) {
    ASSERT_EQ(deviation[key].kind, Json::Kind::kNumber) << key;
    EXPECT_GE(deviation[key].number, 0.0) << key;
  }
  ExpectEvaluationKeys(bench);
}

TEST(CliBench, RejectsAZeroRepeat) {
  ScratchDir scratch("bench-bad");
  const RunResult result =
      RunWheeltrack({"bench", kPaperCase.string(), "--repeat", "0", "--quiet"}, scratch.path());
  EXPECT_NE(result.exit_code, 0);
  EXPECT_EQ(Lines(result.err).size(), 1u) << result.err;
  EXPECT_NE(result.err.find("repeat"), std::string::npos) << result.err;
}

// With the throughput measured (one round): the whole evaluation's speed-up is the mediant of
// the two phases' (serial setup + run over parallel setup + run), so it lies between them.
TEST(CliBench, ThroughputOfAnEvaluationLiesBetweenItsSetupAndItsRun) {
  ScratchDir scratch("bench-threads");
  // --no-eval: the eval_* keys are null (they are asserted in the first test).
  const RunResult result =
      RunWheeltrack({"bench", kPaperCase.string(), "--set", "simulation.duration=0.01", "--repeat",
                     "1", "--quiet", "--no-eval"},
                    scratch.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Json bench = Json::Parse(result.out);
  for (const char* key : {"threads_speedup", "threads_speedup_setup", "threads_speedup_run"}) {
    ASSERT_TRUE(bench.Has(key)) << key;
    ASSERT_EQ(bench[key].kind, Json::Kind::kNumber) << key;
    EXPECT_GT(bench[key].number, 0.0) << key;
  }
  for (const char* key : {"eval_s", "eval_setup_s", "eval_ratio", "eval_max_rel_rms"}) {
    ASSERT_TRUE(bench.Has(key)) << key;
    EXPECT_EQ(bench[key].kind, Json::Kind::kNull) << key;
  }
  const double total = bench["threads_speedup"].number,
               setup = bench["threads_speedup_setup"].number,
               run = bench["threads_speedup_run"].number;
  const double printed = 1e-5 * total;  // 6 significant digits
  EXPECT_GE(total, std::min(setup, run) - printed);
  EXPECT_LE(total, std::max(setup, run) + printed);
}

// A tiny calibration in a spec written here: the pad stiffness alone, from 10 % off, fitted to
// the shipped twin trace (data/calibration/twin-rail-accel.toml) with its offset held at the
// truth, one start and at most 5 iterations (~10 simulations of the 35 ms twin case).
std::string TinyBenchSpec() {
  return "format_version = 1\nname = \"bench-tiny\"\nbase_case = \"" +
         (kSourceDir / "data/cases/twin-short.toml").string() +
         "\"\n"
         "[[parameter]]\nkey = \"track.support.pad_stiffness\"\ninitial = 154e6\n"
         "lower = 50e6\nupper = 400e6\n"
         "[[trace]]\nfile = \"" +
         (kSourceDir / "data/calibration/twin-rail-accel.csv").string() +
         "\"\n"
         "[[trace.channel]]\ncolumn = \"s8\"\noutput = \"rail_accel\"\nnode = 71\n"
         "noise_sd = 11.6345\noffset = { initial = 0.0008, fit = false }\n"
         "[optimizer]\nmethod = \"ceres_lm\"\nstarts = 1\nmax_iterations = 5\nthreads = 2\n";
}

// --calibration without a case: only the calibration object, as calibrate would fit it. The pad
// stiffness SE of this one-parameter fit is ~0.3 %; the noise draw puts its least-squares value
// within ~1 % of the truth (docs/calibration.md, "Measured"), so 3 % is a fit that went wrong.
TEST(CliBench, CalibrationSpecAloneGivesTheCalibrationObject) {
  ScratchDir scratch("bench-calibration");
  const fs::path spec = scratch.path() / "tiny.toml";
  WriteFile(spec, TinyBenchSpec());
  const RunResult result =
      RunWheeltrack({"bench", "--calibration", spec.string(), "--quiet"}, scratch.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");  // --quiet drops calibrate's progress lines
  ASSERT_EQ(Lines(result.out).size(), 1u) << result.out;
  const Json bench = Json::Parse(result.out);
  EXPECT_FALSE(bench.Has("direct_s"));  // no case, no solver benchmark
  ASSERT_TRUE(bench.Has("calibration"));
  const Json& c = bench["calibration"];
  EXPECT_EQ(c["spec"].string, spec.string());
  EXPECT_GT(c["wall_s"].number, 0.0);
  EXPECT_GT(c["evaluations"].number, 1.0);
  EXPECT_NEAR(c["per_evaluation_s"].number, c["wall_s"].number / c["evaluations"].number,
              1e-5 * c["per_evaluation_s"].number);  // 6 significant digits
  EXPECT_TRUE(c["success"].boolean);
  constexpr double kTruePadStiffness = 140e6, kRecovered = 0.03;
  EXPECT_NEAR(c["values"]["track.support.pad_stiffness"].number, kTruePadStiffness,
              kRecovered * kTruePadStiffness);
  // s2 of a fit at the noise floor: 1 +- sqrt(2 / 875) = 1 +- 0.048; 0.15 is 3 of those.
  EXPECT_NEAR(c["s2"].number, 1.0, 0.15);
  // Nothing written: no runs/ folder in the working directory.
  EXPECT_FALSE(fs::exists(scratch.path() / "runs"));
}

TEST(CliBench, ABadCalibrationSpecFailsWithCalibratesOneLineError) {
  ScratchDir scratch("bench-calibration-bad");
  const std::string missing = (scratch.path() / "no-such-spec.toml").string();
  const RunResult result = RunWheeltrack(
      {"bench", kPaperCase.string(), "--calibration", missing, "--quiet"}, scratch.path());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(LineCount(result.err), 1) << result.err;
  EXPECT_EQ(result.err.rfind("wheeltrack: error: ", 0), 0u) << result.err;
  EXPECT_NE(result.err.find("no-such-spec.toml"), std::string::npos) << result.err;
  // The same one line as calibrate's.
  const RunResult calibrate = RunWheeltrack({"calibrate", missing}, scratch.path());
  EXPECT_EQ(calibrate.exit_code, 2);
  EXPECT_EQ(result.err, calibrate.err);
}

TEST(CliBench, NeedsACaseOrASpec) {
  ScratchDir scratch("bench-nothing");
  const RunResult result = RunWheeltrack({"bench", "--quiet"}, scratch.path());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(LineCount(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("--calibration"), std::string::npos) << result.err;
}

// A bad evaluation setting fails at once (before the case's benchmark), naming the key.
TEST(CliBench, RejectsABadEvalSettingBeforeAnyRun) {
  ScratchDir scratch("bench-bad-eval");
  for (const std::string setting : {"integration.no_such_key=1", "integration.solver"}) {
    const RunResult result = RunWheeltrack(
        {"bench", kPaperCase.string(), "--eval-set", setting, "--quiet"}, scratch.path(),
        "-s KILL 20");  // the whole benchmark would take a minute
    EXPECT_EQ(result.exit_code, 2) << setting;
    EXPECT_EQ(result.out, "") << setting;
    EXPECT_EQ(LineCount(result.err), 1) << result.err;
    EXPECT_NE(result.err.find(setting.substr(0, setting.find('='))), std::string::npos)
        << result.err;
  }
}

}  // namespace
}  // namespace wt::cli_test
