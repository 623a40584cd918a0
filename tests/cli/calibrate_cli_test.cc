// `wheeltrack calibrate` through the real binary.
//
// Bad input: each spec in data/bad/calibration/ must exit with status 2, print exactly one line
// "wheeltrack: error: ..." naming the problem, print nothing on stdout, and leave the --out
// parent as it was (no result folder, no hidden staging folder). Every case fails while the spec
// and the traces are read, before a simulation starts. The specs share data/bad/calibration/
// valid_trace.csv (a 0.035 s, 2 kHz trace with an acceleration, a force and a g column) unless
// the trace itself is the problem.
//
// Good path: `wheeltrack synth` then `wheeltrack calibrate` on a one-parameter problem (the
// flat depth), and the result folder's files (a few seconds).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <regex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "base/format.h"
#include "cli/cli_test_support.h"
#include "model/case_io.h"

namespace wt::cli_test {
namespace {

const fs::path kBadCalibrationDir = kBadInputDir / "calibration";
const fs::path kTwinCase = kSourceDir / "data/cases/twin-short.toml";

struct BadSpec {
  std::string name;
  std::string spec;                   // file in data/bad/calibration
  std::vector<std::string> expected;  // substrings of the one error line
};

void PrintTo(const BadSpec& bad, std::ostream* out) { *out << bad.name; }

const std::vector<BadSpec>& BadSpecs() {
  static const std::vector<BadSpec> cases = {
      // The traces.
      {"trace_time_unsorted",
       "trace_time_unsorted.toml",
       {"time_unsorted.csv:13", "time", "is before the time", "strictly increasing"}},
      {"trace_time_duplicate",
       "trace_time_duplicate.toml",
       {"time_duplicate.csv:13", "time", "repeats the time", "strictly increasing"}},
      {"trace_nan", "trace_nan.toml", {"nan_value.csv:22", "s8", "NaN"}},
      {"trace_missing_channel",
       "trace_missing_channel.toml",
       {"valid_trace.csv", "s9", "the trace has no channel 's9'"}},
      {"trace_unit_mismatch",
       "trace_unit_mismatch.toml",
       {"valid_trace.csv", "force", "unit 'N' does not match the mapped output", "m/s^2"}},
      {"trace_shorter_than_window",
       "trace_shorter_than_window.toml",
       {"short_trace.csv", "s8", "covers 0.02 s", "shorter than the simulated window 0.035 s"}},
      // The free parameters.
      {"initial_outside_bounds",
       "initial_outside_bounds.toml",
       {"initial_outside_bounds.toml", "parameter[0].initial", "wheel.defect.depth",
        "outside its bounds"}},
      {"unknown_parameter_key",
       "unknown_parameter_key.toml",
       {"unknown_parameter_key.toml", "parameter[0].key", "track.support.pad_stifness"}},
      {"parameter_listed_twice",
       "parameter_listed_twice.toml",
       {"parameter_listed_twice.toml", "parameter[1].key", "wheel.defect.depth",
        "listed as free twice"}},
      {"lower_above_upper",
       "lower_above_upper.toml",
       {"lower_above_upper.toml", "parameter[0].lower", "wheel.defect.depth",
        "lower bound must be below the upper bound"}},
      // The spec itself.
      {"missing_base_case",
       "missing_base_case.toml",
       {"missing_base_case.toml", "base_case", "required key is missing"}},
      {"unknown_spec_key",
       "unknown_spec_key.toml",
       {"unknown_spec_key.toml:23", "optimizer.max_evaluation", "unknown key",
        "did you mean 'optimizer.max_evaluations'"}},
      {"unknown_mass",
       "unknown_mass.toml",
       {"unknown_mass.toml", "trace.channel.mass", "no vehicle mass named 'wheel_set'"}},
  };
  return cases;
}

class CliCalibrateBadInputTest : public ::testing::TestWithParam<BadSpec> {};

TEST_P(CliCalibrateBadInputTest, ExitsWithStatus2AndOneLineAndWritesNothing) {
  const BadSpec& bad = GetParam();
  ScratchDir scratch("calibrate-bad-" + bad.name);
  WriteFile(scratch.path() / "notes.txt", "someone's notes\n");
  const std::set<std::string> before = scratch.Entries();

  const RunResult result = RunWheeltrack({"calibrate", (kBadCalibrationDir / bad.spec).string(),
                                          "--out", (scratch.path() / "result").string()},
                                         scratch.path());

  ExpectCleanInputError(result, bad.expected, scratch, before);
}

INSTANTIATE_TEST_SUITE_P(CliCalibrateBadInputs, CliCalibrateBadInputTest,
                         ::testing::ValuesIn(BadSpecs()),
                         [](const ::testing::TestParamInfo<BadSpec>& info) {
                           return info.param.name;
                         });

// Every spec in data/bad/calibration is a case above, and every trace there is read by a spec.
TEST(CliCalibrateBadInputFiles, EveryFileIsExercised) {
  std::set<std::string> specs, referenced;
  for (const BadSpec& bad : BadSpecs()) specs.insert(bad.spec);
  for (const auto& entry : fs::directory_iterator(kBadCalibrationDir)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".toml") {
      EXPECT_TRUE(specs.count(name)) << "data/bad/calibration/" << name << " is not a case";
      const std::string text = ReadFile(entry.path());
      const std::regex file("file = \"([^\"]+)\"");
      for (auto it = std::sregex_iterator(text.begin(), text.end(), file);
           it != std::sregex_iterator(); ++it)
        referenced.insert((*it)[1]);
    }
  }
  for (const auto& entry : fs::directory_iterator(kBadCalibrationDir)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".csv") {
      EXPECT_TRUE(referenced.count(name)) << "data/bad/calibration/" << name << " is not used";
    }
  }
  for (const std::string& spec : specs) EXPECT_TRUE(fs::exists(kBadCalibrationDir / spec)) << spec;
}

// --- Good path ------------------------------------------------------------------------------

constexpr double kTrueDepth = 0.001;  // m, twin-short's flat depth

std::string TinySpec() { return TinyDepthSpec(5); }

TEST(CliCalibrateGoodPath, SynthThenCalibrateWritesTheResultFolder) {
  ScratchDir scratch("calibrate-good");
  // Noise sd 10 m/s^2 (~4 % of the signal's RMS), the spec's noise_sd; no offset.
  const RunResult synth = RunWheeltrack(
      {"synth", kTwinCase.string(), "--channel", "s8=rail_accel:node=71", "--rate", "25600",
       "--noise", "10", "--seed", "3", "--out", (scratch.path() / "trace.csv").string()},
      scratch.path());
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  WriteFile(scratch.path() / "spec.toml", TinySpec());

  const fs::path out = scratch.path() / "out";
  const RunResult run =
      RunWheeltrack({"calibrate", "spec.toml", "--out", out.string()}, scratch.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("wheel.defect.depth = "), std::string::npos) << run.out;
  // Exactly the result files and the ownership marker, and no staging folder next to them.
  std::set<std::string> files;
  for (const auto& entry : fs::directory_iterator(out))
    files.insert(entry.path().filename().string());
  EXPECT_EQ(files,
            (std::set<std::string>{".wheeltrack-run.json", "calibration.json", "evaluations.csv",
                                   "fitted_s8.csv", "case.fitted.toml", "spec.fitted.toml"}));
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"trace.csv", "spec.toml", "out"}));

  // calibration.json
  const Json json = Json::Parse(ReadFile(out / "calibration.json"));
  ASSERT_EQ(json["parameters"].array.size(), 1u);
  const Json& depth = json["parameters"].array[0];
  EXPECT_EQ(depth["name"].string, "wheel.defect.depth");
  const double value = depth["value"].number, se = depth["standard_error"].number;
  std::printf("[CliCalibrateGoodPath] depth %.7g m (truth %g), SE %.3g, %g evaluations, %s\n",
              value, kTrueDepth, se, json["evaluations"].number,
              json["termination"].string.c_str());
  // Five LM iterations from 30 % off reach the minimum of this one-parameter problem (it stops on
  // the function tolerance after ~4); its SE is ~1.2e-6 m (0.12 %), so 1 % of the truth is a
  // loose bound on a converged fit, and 4 SE the statistical one.
  EXPECT_NEAR(value, kTrueDepth, 0.01 * kTrueDepth);
  EXPECT_GT(se, 0.0);
  EXPECT_LT(se, 0.01 * kTrueDepth);
  EXPECT_LE(std::abs(value - kTrueDepth), 4 * se);
  EXPECT_TRUE(depth["well_determined"].boolean);
  ASSERT_EQ(json["correlation"].array.size(), 1u);
  ASSERT_EQ(json["correlation"].array[0].array.size(), 1u);
  EXPECT_EQ(json["correlation"].array[0].array[0].number, 1.0);
  EXPECT_GE(json["condition_number"].number, 1.0);
  const std::vector<Json>& history = json["cost_history"].array;
  ASSERT_GE(history.size(), 2u);
  for (size_t i = 1; i < history.size(); ++i)
    EXPECT_LE(history[i].number, history[i - 1].number) << "cost_history[" << i << "]";
  EXPECT_LT(history.back().number, 0.1 * history.front().number);
  EXPECT_FALSE(json["termination"].string.empty());
  EXPECT_TRUE(json["success"].boolean);
  EXPECT_EQ(json["failures"].number, 0);
  EXPECT_EQ(json["warnings"].kind, Json::Kind::kArray);
  EXPECT_TRUE(json["warnings"].array.empty());
  EXPECT_NEAR(json["s2"].number, 1.0, 0.15);  // noise_sd is the true sd; m - n = 875

  // evaluations.csv: a header and one row per evaluation.
  const std::vector<std::string> rows = Lines(ReadFile(out / "evaluations.csv"));
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[0], "index,purpose,wheel.defect.depth,cost,status,wall_time_s");
  EXPECT_EQ(static_cast<double>(rows.size() - 1), json["evaluations"].number);
  for (size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> fields = SplitCsvLine(rows[i]);
    ASSERT_EQ(fields.size(), 6u) << rows[i];
    EXPECT_EQ(fields[0], std::to_string(i - 1));
    EXPECT_TRUE(fields[1] == "residual" || fields[1] == "jacobian" || fields[1] == "analysis")
        << rows[i];
    EXPECT_EQ(fields[4], "ok") << rows[i];
  }

  // fitted_s8.csv: the measured samples, the model at the fit and the scaled residual.
  const std::vector<std::string> fitted = Lines(ReadFile(out / "fitted_s8.csv"));
  ASSERT_FALSE(fitted.empty());
  EXPECT_EQ(fitted[0], "time [s],measured [m/s^2],simulated [m/s^2],residual [sd]");
  EXPECT_EQ(fitted.size(), Lines(ReadFile(scratch.path() / "trace.csv")).size());

  // case.fitted.toml: a case with the fitted depth, which `wheeltrack simulate` runs.
  const Case fitted_case = LoadCase((out / "case.fitted.toml").string());
  EXPECT_NEAR(fitted_case.wheel.defect.depth, value, 1e-8 * value);
  const RunResult simulate = RunWheeltrack({"simulate", (out / "case.fitted.toml").string(),
                                            "--out", (scratch.path() / "sim").string(), "--quiet"},
                                           scratch.path());
  EXPECT_EQ(simulate.exit_code, 0) << simulate.err;
  EXPECT_TRUE(fs::exists(scratch.path() / "sim" / "summary.json"));
}

// spec.fitted.toml seeds a new calibration where the last one ended, offsets included: the
// depth and the clock offset (0.8 ms, started at 0 and aligned by the first run) start at their
// fitted values, the offset is not aligned again (align_offset = false), and the second run
// converges from its first start in fewer evaluations to the same point (within 0.05 SE: both
// stop within the cost tolerance of one minimum).
TEST(CliCalibrateGoodPath, SpecFittedTomlRestartsFromTheFitOffsetsIncluded) {
  ScratchDir scratch("calibrate-seed");
  const RunResult synth =
      RunWheeltrack({"synth", kTwinCase.string(), "--channel", "s8=rail_accel:node=71", "--rate",
                     "25600", "--noise", "10", "--offset", "0.0008", "--seed", "3", "--out",
                     (scratch.path() / "trace.csv").string()},
                    scratch.path());
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  std::string spec = TinySpec();
  spec.replace(spec.find("noise_sd = 10.0\n"), 16,
               "noise_sd = 10.0\noffset = { initial = 0.0, lower = -0.002, upper = 0.002, "
               "fit = true }\n");
  spec.replace(spec.find("max_iterations = 5"), 18, "max_iterations = 30");
  WriteFile(scratch.path() / "spec.toml", spec);
  const RunResult first =
      RunWheeltrack({"calibrate", "spec.toml", "--out", "first"}, scratch.path());
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string seeded = ReadFile(scratch.path() / "first/spec.fitted.toml");
  EXPECT_NE(seeded.find("align_offset = false"), std::string::npos) << seeded;
  const RunResult second = RunWheeltrack(
      {"calibrate", (scratch.path() / "first/spec.fitted.toml").string(), "--out", "second"},
      scratch.path());
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(second.err.find("aligned s8.offset"), std::string::npos) << second.err;
  const Json a = Json::Parse(ReadFile(scratch.path() / "first/calibration.json"));
  const Json b = Json::Parse(ReadFile(scratch.path() / "second/calibration.json"));
  ASSERT_EQ(a["parameters"].array.size(), 2u);
  ASSERT_EQ(b["parameters"].array.size(), 2u);
  for (size_t j = 0; j < 2; ++j) {
    const Json& pa = a["parameters"].array[j];
    const Json& pb = b["parameters"].array[j];
    EXPECT_EQ(pb["initial"].number, pa["value"].number) << pa["name"].string;
    EXPECT_NEAR(pb["value"].number, pa["value"].number, 0.05 * pa["standard_error"].number)
        << pa["name"].string;
  }
  EXPECT_NEAR(a["parameters"].array[1]["value"].number, 0.0008, 1e-5);
  EXPECT_LT(b["evaluations"].number, a["evaluations"].number);
  EXPECT_EQ(b["best_start"].number, 1);
}

// --- No false success ------------------------------------------------------------------------

// The good path's trace and spec, with the spec's text edited and the trace's time column
// shifted.
struct TinyRun {
  explicit TinyRun(const std::string& name) : scratch("calibrate-" + name) {}
  ScratchDir scratch;
  RunResult result;
};

using Edits = std::vector<std::pair<std::string, std::string>>;  // {from, to} in TinySpec()

std::unique_ptr<TinyRun> RunTiny(const std::string& name, const Edits& edits,
                                 double time_shift = 0.0) {
  auto run = std::make_unique<TinyRun>(name);
  const fs::path dir = run->scratch.path();
  const RunResult synth = RunWheeltrack(
      {"synth", kTwinCase.string(), "--channel", "s8=rail_accel:node=71", "--rate", "25600",
       "--noise", "10", "--seed", "3", "--out", (dir / "trace.csv").string()},
      dir);
  EXPECT_EQ(synth.exit_code, 0) << synth.err;
  if (time_shift != 0.0) {  // the time column moved by time_shift
    std::string shifted;
    const std::vector<std::string> lines = Lines(ReadFile(dir / "trace.csv"));
    for (size_t i = 0; i < lines.size(); ++i) {
      const size_t comma = lines[i].find(',');
      shifted += i == 0 ? lines[i]
                        : FormatShortest(std::stod(lines[i].substr(0, comma)) + time_shift) +
                              lines[i].substr(comma);
      shifted += "\n";
    }
    WriteFile(dir / "trace.csv", shifted);
  }
  std::string spec = TinySpec();
  for (const auto& [from, to] : edits) spec.replace(spec.find(from), from.size(), to);
  WriteFile(dir / "spec.toml", spec);
  run->result = RunWheeltrack({"calibrate", "spec.toml", "--out", (dir / "out").string()}, dir);
  return run;
}

TEST(CliCalibrateNoFalseSuccess, ANoiseSdThreeTimesTooSmallExitsWith5AndSaysWhy) {
  // The synth noise is 10 m/s^2; the spec states 10/3: s^2 ~ 9, above the 99.9 % band.
  const auto run = RunTiny("noise-understated", {{"noise_sd = 10.0", "noise_sd = 3.333"}});
  EXPECT_EQ(run->result.exit_code, 5) << run->result.out << run->result.err;
  EXPECT_NE(run->result.out.find("warning: s^2 = "), std::string::npos) << run->result.out;
  EXPECT_NE(run->result.out.find("above the 99.9 % band"), std::string::npos) << run->result.out;
  const Json json = Json::Parse(ReadFile(run->scratch.path() / "out" / "calibration.json"));
  EXPECT_FALSE(json["success"].boolean);
  EXPECT_TRUE(json["converged"].boolean);
  EXPECT_FALSE(json["describes_data"].boolean);
  EXPECT_EQ(json["noise_test"]["verdict"].string, "above");
  // The final line counts evaluations and simulations apart.
  const std::regex counts("[0-9]+ evaluations, [0-9]+ simulations \\(0 failed\\)");
  EXPECT_TRUE(std::regex_search(run->result.out, counts)) << run->result.out;
}

TEST(CliCalibrateNoFalseSuccess, ADepthOnItsBoundExitsWith5UnlessAllowed) {
  // The truth (1 mm) beyond the upper bound, 0.9 mm: the fit ends on it.
  const Edits kOnBound = {{"initial = 0.0013", "initial = 0.0007"},
                          {"upper = 0.003", "upper = 0.0009"}};
  const auto run = RunTiny("depth-on-bound", kOnBound);
  EXPECT_EQ(run->result.exit_code, 5) << run->result.out << run->result.err;
  EXPECT_NE(run->result.out.find("wheel.defect.depth = 0.0009 ended at its upper bound"),
            std::string::npos)
      << run->result.out;
  const auto allowed = RunTiny(
      "depth-on-bound-allowed",
      {kOnBound[0], kOnBound[1], {"upper = 0.0009", "upper = 0.0009\nallow_at_bound = true"}});
  // Allowed on its bound, the depth is still a poor fit: s^2 decides.
  EXPECT_NE(allowed->result.out.find("allow_at_bound is set"), std::string::npos)
      << allowed->result.out;
}

TEST(CliCalibrateNoFalseSuccess, ATraceOutsideTheSimulatedWindowIsBadInputAndTheOffsetFixesIt) {
  // A measured time base starting at 12.3 s, the offset held at 0.
  const auto run = RunTiny("late-trace", {}, 12.3);
  EXPECT_EQ(run->result.exit_code, 2) << run->result.out << run->result.err;
  EXPECT_NE(run->result.err.find("trace.csv: s8: the trace's times 12.3 to"), std::string::npos)
      << run->result.err;
  EXPECT_NE(run->result.err.find("lie entirely outside the simulated window"), std::string::npos)
      << run->result.err;
  EXPECT_FALSE(fs::exists(run->scratch.path() / "out"));

  // What the user sets (model time = measured time + offset): the offset at -12.3 s, fitted
  // within +-2 ms. The fit then succeeds, the offset found within 1 us of -12.3 s (the synth
  // trace has no offset; the offset's SE is ~0.2 us).
  const auto fixed = RunTiny("late-trace-offset",
                             {{"noise_sd = 10.0",
                               "noise_sd = 10.0\noffset = { initial = -12.3, "
                               "lower = -12.302, upper = -12.298, fit = true }"}},
                             12.3);
  EXPECT_EQ(fixed->result.exit_code, 0) << fixed->result.out << fixed->result.err;
  const Json json = Json::Parse(ReadFile(fixed->scratch.path() / "out" / "calibration.json"));
  ASSERT_EQ(json["parameters"].array.size(), 2u);
  EXPECT_EQ(json["parameters"].array[1]["name"].string, "s8.offset");
  constexpr double kOffsetResolution = 1e-6;  // s: 5 SE
  EXPECT_NEAR(json["parameters"].array[1]["value"].number, -12.3, kOffsetResolution);
}

}  // namespace
}  // namespace wt::cli_test
