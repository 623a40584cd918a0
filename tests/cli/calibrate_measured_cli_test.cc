// `wheeltrack calibrate` on the shipped twin (data/calibration/twin-rail-accel.toml) with its
// trace converted by scipy.io.savemat and h5py (tests/io/write_measured_files.py) to .mat v5,
// .mat v7.3 and HDF5: the same fit as from the CSV; and bad .mat/HDF5 files: exit 2, one line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cli/cli_test_support.h"
#include "io/measured_files_support.h"

namespace wt::cli_test {
namespace {

const fs::path kTwinSpec = kSourceDir / "data/calibration/twin-rail-accel.toml";
const fs::path kTwinCsv = kSourceDir / "data/calibration/twin-rail-accel.csv";
// The readers give the CSV reader's doubles (tests/io/measured_file_test.cc), so the fit is the
// same computation (measured: bit-identical values); the bound only allows for a different
// summation order of the threads.
constexpr double kSameFitRelative = 1e-9;

void Replace(std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

// The twin spec with its trace entry's file line replaced by `trace_keys` and `channel_keys`
// added to its channel.
std::string TwinSpec(const std::string& trace_keys, const std::string& channel_keys) {
  std::string text = ReadFile(kTwinSpec);
  Replace(text, "base_case = \"../cases/twin-short.toml\"",
          "base_case = \"" + (kSourceDir / "data/cases/twin-short.toml").string() + "\"");
  Replace(text, "file = \"twin-rail-accel.csv\"", trace_keys);
  Replace(text, "column = \"s8\"", "column = \"s8\"\n" + channel_keys);
  return text;
}

class CalibrateMeasured : public ::testing::Test {
 protected:
  void SetUp() override {
    WT_WRITE_MEASURED_FILES_OR_SKIP("trace '" + kTwinCsv.string() + "'", files_.path());
    WT_WRITE_MEASURED_FILES_OR_SKIP("bad", files_.path());
  }
  std::string In(const std::string& name) const { return (files_.path() / name).string(); }
  ScratchDir files_{"calibrate-measured-files"};
};

Json Fit(const std::string& spec, const std::string& label) {
  ScratchDir scratch("calibrate-measured-" + label);
  WriteFile(scratch.path() / "spec.toml", spec);
  // The whole fit (43 evaluations, about 2.5 s on this machine): the converged values too.
  const RunResult result =
      RunWheeltrack({"calibrate", "spec.toml", "--out", "fit"}, scratch.path());
  EXPECT_EQ(result.exit_code, 0) << label << ": " << result.err;
  if (result.exit_code != 0) return Json{};
  return Json::Parse(ReadFile(scratch.path() / "fit/calibration.json"));
}

TEST_F(CalibrateMeasured, MatV5V73AndHdf5GiveTheCsvFit) {
  const Json csv = Fit(TwinSpec("file = \"" + kTwinCsv.string() + "\"", ""), "csv");
  ASSERT_EQ(csv.kind, Json::Kind::kObject);
  const std::vector<std::pair<std::string, std::string>> variants = {
      {TwinSpec("file = \"" + In("trace.mat") + "\"\ntime = \"time\"", "unit = \"m/s^2\""), "v5"},
      {TwinSpec("file = \"" + In("trace73.mat") + "\"\ntime = \"time\"",
                "variable = \"meas.s8\"\nunit = \"m/s^2\""),
       "v73"},
      {TwinSpec("file = \"" + In("trace.h5") + "\"\ntime = \"/time\"",
                "variable = \"/sensors/s8\""),
       "hdf5"}};
  const std::vector<Json>& expected = csv["parameters"].array;
  ASSERT_GE(expected.size(), 5u);  // four parameters and the offset
  for (const auto& [spec, label] : variants) {
    SCOPED_TRACE(label);
    const Json fit = Fit(spec, label);
    ASSERT_EQ(fit.kind, Json::Kind::kObject);
    EXPECT_EQ(fit["evaluations"].number, csv["evaluations"].number);
    const std::vector<Json>& got = fit["parameters"].array;
    ASSERT_EQ(got.size(), expected.size());
    for (size_t j = 0; j < got.size(); ++j) {
      EXPECT_EQ(got[j]["name"].string, expected[j]["name"].string);
      const double want = expected[j]["value"].number;
      EXPECT_NEAR(got[j]["value"].number, want, kSameFitRelative * std::abs(want))
          << expected[j]["name"].string;
      // Far from the start: the fit moved, so equal values are the same computation.
      EXPECT_NE(want, expected[j]["initial"].number) << expected[j]["name"].string;
    }
    EXPECT_NEAR(fit["s2"].number, csv["s2"].number, kSameFitRelative * csv["s2"].number);
  }
}

TEST_F(CalibrateMeasured, BadFilesExitTwoWithOneLineNamingFileAndVariable) {
  struct Bad {
    std::string file, trace_keys, channel_keys, variable, reason;
  };
  const std::vector<Bad> cases = {
      {"bad.mat", "time = \"time\"", "variable = \"missing\"\nunit = \"m\"", "missing",
       "no variable 'missing'"},
      {"bad.mat", "time = \"time\"", "variable = \"matrix\"\nunit = \"m\"", "matrix",
       "a 3x4 array, expected a vector"},
      {"bad.mat", "time = \"time\"", "variable = \"text\"\nunit = \"m\"", "text",
       "is char (text), expected numbers"},
      {"bad.mat", "time = \"time\"", "variable = \"nan\"\nunit = \"m\"", "nan",
       "element 18 is nan"},
      {"bad.h5", "", "variable = \"x\"", "x", "no time"},
      {"bad.h5", "time = \"time\"", "variable = \"short\"", "short",
       "50 samples, but the time 'time' has 100"},
      {"bad.h5", "time = \"time\"", "variable = \"in_g\"\nunit = \"m/s^2\"", "in_g",
       "the spec's unit 'm/s^2' disagrees with the file's unit 'g'"}};
  for (const Bad& bad : cases) {
    SCOPED_TRACE(bad.variable);
    ScratchDir scratch("calibrate-measured-bad");
    WriteFile(scratch.path() / "spec.toml",
              TwinSpec("file = \"" + In(bad.file) + "\"\n" + bad.trace_keys, bad.channel_keys));
    const std::set<std::string> before = scratch.Entries();
    const RunResult result =
        RunWheeltrack({"calibrate", "spec.toml", "--out", "fit"}, scratch.path());
    ExpectCleanInputError(result, {In(bad.file) + ": " + bad.variable + ": " + bad.reason}, scratch,
                          before);
  }
}

TEST_F(CalibrateMeasured, SpecKeysOfTheOtherFormatAreRefused) {
  ScratchDir scratch("calibrate-measured-spec");
  WriteFile(scratch.path() / "spec.toml",
            TwinSpec("file = \"" + kTwinCsv.string() + "\"\ntime = \"time\"", ""));
  const std::set<std::string> before = scratch.Entries();
  ExpectCleanInputError(RunWheeltrack({"calibrate", "spec.toml", "--out", "fit"}, scratch.path()),
                        {"spec.toml: trace[0].time: only for .mat and HDF5 files"}, scratch,
                        before);
  // Any other extension is read as a CSV, as before the other formats.
  std::filesystem::copy_file(kTwinCsv, scratch.path() / "trace.txt");
  WriteFile(scratch.path() / "spec.toml", TwinSpec("file = \"trace.txt\"\ntime = \"time\"", ""));
  const std::set<std::string> with_txt = scratch.Entries();
  ExpectCleanInputError(RunWheeltrack({"calibrate", "spec.toml", "--out", "fit"}, scratch.path()),
                        {"spec.toml: trace[0].time: only for .mat and HDF5 files"}, scratch,
                        with_txt);
}

}  // namespace
}  // namespace wt::cli_test
