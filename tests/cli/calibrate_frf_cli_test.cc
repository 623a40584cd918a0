// `wheeltrack calibrate` with [[frf]] and [[decay_rate]] data through the real binary: each spec in
// data/bad/frf/ exits with status 2 and one line naming the file (and line) and the column or key,
// leaving the
// --out parent as it was; and the hammer-twin sample runs and writes fitted_frf<k>.csv.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "cli/cli_test_support.h"

namespace wt::cli_test {
namespace {

const fs::path kBadFrfDir = kBadInputDir / "frf";

struct BadFrfSpec {
  std::string name, spec;
  std::vector<std::string> expected;
};

void PrintTo(const BadFrfSpec& bad, std::ostream* out) { *out << bad.name; }

const std::vector<BadFrfSpec>& BadFrfSpecs() {
  static const std::vector<BadFrfSpec> cases = {
      {"frequency_not_increasing",
       "frequency_not_increasing.toml",
       {"frequency_not_increasing.csv:5: frequency:", "70 Hz is not above the previous 80 Hz"}},
      {"negative_frequency",
       "negative_frequency.toml",
       {"negative_frequency.csv:2: frequency:", "-20 Hz: must be > 0"}},
      {"nan_value", "nan_value.toml", {"nan_value.csv:4: p.real:", "NaN"}},
      {"mixed_units", "mixed_units.toml", {"mixed_units.csv:1: p.imag:", "mixed units"}},
      {"unknown_unit", "unknown_unit.toml", {"unknown_unit.csv:1: p.real:", "not an FRF unit"}},
      {"zero_magnitude",
       "zero_magnitude.toml",
       {"zero_magnitude.csv:3: p.magnitude:", "must be > 0"}},
      {"response_off_track",
       "response_off_track.toml",
       {"response_off_track.toml: frf[0].respond:", "rail:node=999", "no such rail node"}},
      {"sleeper_off_track",
       "sleeper_off_track.toml",
       {"sleeper_off_track.toml: frf[0].respond:", "sleeper:40", "no such sleeper"}},
      {"band_without_frequency",
       "band_without_frequency.toml",
       {"frf[0].band_hz:", "no frequency", "[1000, 2000] Hz"}},
      {"missing_column", "missing_column.toml", {"frf[0].column:", "no FRF 'q'"}},
      {"unidentifiable_parameter",
       "unidentifiable_parameter.toml",
       {"parameter[0].key:", "wheel.defect.depth", "does not change the track's frequency"}},
      {"column_not_the_response",
       "column_not_the_response.toml",
       {"frf[0].respond:", "'sleeper:20', but the column 'rail:node=156'"}},
      {"repeated_frf", "repeated_frf.toml", {"frf[1]:", "repeats frf[0]", "count twice"}},
      // Decay rates ([[decay_rate]]).
      {"tdr_below_100hz",
       "tdr_below_100hz.toml",
       {"decay_rate[0]:", "50 Hz is outside EN 15461's 100 Hz .. 5 kHz"}},
      {"tdr_not_increasing",
       "tdr_not_increasing.toml",
       {"tdr_not_increasing.csv:4: band_centre:", "125 Hz", "must increase"}},
      {"tdr_nan", "tdr_nan.toml", {"tdr_nan.csv:3: decay_rate:", "NaN"}},
      {"tdr_not_third_octave",
       "tdr_not_third_octave.toml",
       {"decay_rate[0]:", "130 Hz is not a one-third-octave band centre"}},
      {"tdr_excite_not_on_rail",
       "tdr_excite_not_on_rail.toml",
       {"decay_rate[0]:", "sleeper:16", "needs a force on the rail"}},
  };
  return cases;
}

class CliCalibrateFrfBadInputTest : public ::testing::TestWithParam<BadFrfSpec> {};

TEST_P(CliCalibrateFrfBadInputTest, ExitsWithStatus2AndOneLineAndWritesNothing) {
  const BadFrfSpec& bad = GetParam();
  ScratchDir scratch("calibrate-frf-bad-" + bad.name);
  const std::set<std::string> before = scratch.Entries();
  const RunResult result = RunWheeltrack(
      {"calibrate", (kBadFrfDir / bad.spec).string(), "--out", (scratch.path() / "r").string()},
      scratch.path());
  ExpectCleanInputError(result, bad.expected, scratch, before);
}

INSTANTIATE_TEST_SUITE_P(CliCalibrateFrfBadInputs, CliCalibrateFrfBadInputTest,
                         ::testing::ValuesIn(BadFrfSpecs()),
                         [](const ::testing::TestParamInfo<BadFrfSpec>& info) {
                           return info.param.name;
                         });

TEST(CliCalibrateFrfBadInputFiles, EverySpecIsACase) {
  std::set<std::string> specs;
  for (const BadFrfSpec& bad : BadFrfSpecs()) specs.insert(bad.spec);
  for (const auto& entry : fs::directory_iterator(kBadFrfDir)) {
    if (entry.path().extension() == ".toml") {
      EXPECT_TRUE(specs.count(entry.path().filename().string())) << entry.path();
    }
  }
}

TEST(CliCalibrateFrf, SynthFrfOptionsAreChecked) {
  ScratchDir scratch("synth-frf-bad");
  const std::set<std::string> before = scratch.Entries();
  const std::string out = (scratch.path() / "h.csv").string();
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"--frf-excite", "rail:node=156", "--out", out}, {"--frf-respond", "at least one"}},
      {{"--frf-excite", "rail:node=156", "--frf-respond", "rail:node=999", "--out", out},
       {"rail:node=999", "no such rail node"}},
      {{"--frf-excite", "rail:node=156", "--frf-respond", "sleeper:16", "--from", "-1", "--out",
        out},
       {"--from: -1"}},
      {{"--channel", "s8=rail_accel:node=71", "--out", out}, {"--rate", "sampling rate"}},
  };
  for (const auto& [args, expected] : cases) {
    std::vector<std::string> command = {"synth", kPaperCase.string()};
    command.insert(command.end(), args.begin(), args.end());
    ExpectCleanInputError(RunWheeltrack(command, scratch.path()), expected, scratch, before);
  }
}

// The sample of docs/calibration.md: data/calibration/hammer-twin.toml fits in about a second.
TEST(CliCalibrateFrf, HammerTwinSampleFitsAndWritesTheFittedFrfs) {
  ScratchDir scratch("calibrate-frf-good");
  const fs::path out = scratch.path() / "result";
  const RunResult result =
      RunWheeltrack({"calibrate", (kSourceDir / "data/calibration/hammer-twin.toml").string(),
                     "--out", out.string()},
                    scratch.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* file : {"calibration.json", "fitted_frf1.csv", "fitted_frf2.csv"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  const std::string csv = ReadFile(out / "fitted_frf2.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "frequency [Hz],measured.magnitude [m/N],measured.phase [deg],fitted.magnitude "
            "[m/N],fitted.phase [deg]");
  EXPECT_NE(ReadFile(out / "calibration.json").find("\"respond\": \"sleeper:16\""),
            std::string::npos);
}

// The sample with the decay rate as well (data/calibration/hammer-twin-tdr.toml).
TEST(CliCalibrateFrf, HammerTwinWithDecayRateWritesTheFittedBands) {
  ScratchDir scratch("calibrate-tdr-good");
  const fs::path out = scratch.path() / "result";
  const RunResult result =
      RunWheeltrack({"calibrate", (kSourceDir / "data/calibration/hammer-twin-tdr.toml").string(),
                     "--out", out.string()},
                    scratch.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string csv = ReadFile(out / "fitted_decay1.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "band_centre [Hz],measured [dB/m],fitted [dB/m]");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 19);  // header + 18 bands
}

}  // namespace
}  // namespace wt::cli_test
