// Every refused .mat and HDF5 input of io/measured_file.h gives one InputError line
// "file: variable: reason" (files by tests/io/write_measured_files.py, "bad").
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "base/errors.h"
#include "cli/cli_test_support.h"
#include "io/measured_file.h"
#include "io/measured_files_support.h"

namespace wt {
namespace {

struct BadCase {
  std::string file, variable, time, unit;
  std::optional<double> rate_hz;
  std::string where, reason;  // the expected message: file + ": " + where + ": " + reason
};

const std::string kAllowed = "s, m, m/s, m/s^2, g, N, N/m, rad, -";

const std::vector<BadCase> kBadCases = {
    {"bad.mat",
     "matrx",
     "time",
     "m",
     {},
     "matrx",
     "no variable 'matrx' in the file (did you mean 'matrix'?)"},
    {"bad.mat", "matrix", "time", "m", {}, "matrix", "a 3x4 array, expected a vector (1xN or Nx1)"},
    {"bad.mat",
     "scalar",
     "time",
     "m",
     {},
     "scalar",
     "a single value, expected a vector of samples"},
    {"bad.mat", "empty", "time", "m", {}, "empty", "empty (0x0)"},
    {"bad.mat", "text", "time", "m", {}, "text", "is char (text), expected numbers"},
    {"bad.mat", "cell", "time", "m", {}, "cell", "is a cell array, expected numbers"},
    {"bad.mat", "meas", "time", "m", {}, "meas", "is a struct, expected numbers"},
    {"bad.mat", "flags", "time", "m", {}, "flags", "is logical, expected numbers"},
    {"bad.mat", "meas.y", "time", "m", {}, "meas.y", "the struct 'meas' has no field 'y'"},
    {"bad.mat", "x.y", "time", "m", {}, "x.y", "'x' is numeric, not a struct (no field 'y')"},
    {"bad.mat", "nan", "time", "m", {}, "nan", "element 18 is nan, not a finite number"},
    {"bad.mat", "inf", "time", "m", {}, "inf", "element 4 is inf, not a finite number"},
    {"bad.mat", "short", "time", "m", {}, "short", "50 samples, but the time 'time' has 100"},
    {"bad.mat", "z", "time", "m", {}, "z", "complex numbers, expected real ones"},
    {"bad.mat",
     "x",
     "backwards",
     "m",
     {},
     "backwards",
     "the time must increase strictly: element 2 (0.098) after 0.099"},
    {"bad.mat",
     "x",
     "",
     "m",
     {},
     "x",
     "no time: give the spec's time (a time vector) or rate_hz, or write a rate_hz attribute on "
     "the dataset"},
    {"bad.mat",
     "x",
     "time",
     "",
     {},
     "x",
     "no unit: give the channel's unit in the spec (one of " + kAllowed + ")"},
    {"bad.h5", "/xx", "/time", "", {}, "/xx", "no dataset '/xx' in the file (did you mean '/x'?)"},
    {"bad.h5", "/sensors/x", "/time", "", {}, "/sensors/x", "no dataset '/sensors/x' in the file"},
    {"bad.h5", "group", "/time", "m", {}, "group", "a group (or a named type), not a dataset"},
    {"bad.h5", "matrix", "/time", "m", {}, "matrix", "a 3x4 array, expected a vector (1xN or Nx1)"},
    {"bad.h5", "scalar", "/time", "m", {}, "scalar", "a scalar, expected a vector of samples"},
    {"bad.h5", "text", "/time", "m", {}, "text", "holds text, expected numbers"},
    {"bad.h5", "nan", "/time", "", {}, "nan", "element 18 is nan, not a finite number"},
    {"bad.h5", "short", "/time", "", {}, "short", "50 samples, but the time '/time' has 100"},
    {"bad.h5", "z", "/time", "", {}, "z", "complex numbers, expected real ones"},
    {"bad.h5",
     "no_unit",
     "/time",
     "",
     {},
     "no_unit",
     "no unit: give the channel's unit in the spec (one of " + kAllowed + ")"},
    {"bad.h5",
     "in_g",
     "/time",
     "m/s^2",
     {},
     "in_g",
     "the spec's unit 'm/s^2' disagrees with the file's unit 'g'"},
    {"bad.h5",
     "odd_unit",
     "/time",
     "",
     {},
     "odd_unit",
     "unknown unit 'furlong'; allowed: " + kAllowed},
    {"bad.h5", "rated", "", "", 2000.0, "rated",
     "the spec's rate_hz 2000 disagrees with the file's attribute rate_hz 1000"},
    {"bad.h5",
     "x",
     "",
     "",
     {},
     "x",
     "no time: give the spec's time (a time vector) or rate_hz, or write a rate_hz attribute on "
     "the dataset"},
};

TEST(MeasuredTraceErrors, EachBadInputIsOneLineNamingFileAndVariable) {
  cli_test::ScratchDir scratch("measured-bad");
  WT_WRITE_MEASURED_FILES_OR_SKIP("bad", scratch.path());
  for (const BadCase& c : kBadCases) {
    MeasuredTraceRequest r;
    r.file = (scratch.path() / c.file).string();
    r.time = c.time;
    r.rate_hz = c.rate_hz;
    r.channels.push_back({"x", c.variable, c.unit});
    SCOPED_TRACE(c.file + " " + c.variable);
    try {
      ReadMeasuredTrace(r);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), r.file + ": " + c.where + ": " + c.reason);
    }
  }
  // A good row of the same files reads (so that the refusals above are the files' doing).
  MeasuredTraceRequest good;
  good.file = (scratch.path() / "bad.h5").string();
  good.time = "/time";
  good.channels.push_back({"x", "x", ""});
  EXPECT_EQ(ReadMeasuredTrace(good).channels[0].values.size(), 100u);
}

TEST(MeasuredTraceErrors, FilesThatAreNotMatOrHdf5) {
  cli_test::ScratchDir scratch("measured-not");
  const std::string text = (scratch.path() / "text.mat").string(),
                    h5 = (scratch.path() / "t.h5").string();
  cli_test::WriteFile(text, "time [s],x [m]\n0,1\n");
  cli_test::WriteFile(h5, "time [s],x [m]\n0,1\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {text, text + ": not a MATLAB .mat file (v5, v7 or v7.3) matio can read"},
      {h5, h5 + ": not an HDF5 file"},
      {(scratch.path() / "none.h5").string(),
       (scratch.path() / "none.h5").string() + ": cannot open the file"},
      {scratch.path().string() + "/folder.mat", ""}};
  std::filesystem::create_directory(scratch.path() / "folder.mat");
  for (const auto& [file, message] : cases) {
    MeasuredTraceRequest r;
    r.file = file;
    r.channels.push_back({"x", "x", "m"});
    try {
      ReadMeasuredTrace(r);
      ADD_FAILURE() << file << " accepted";
    } catch (const InputError& e) {
      if (!message.empty())
        EXPECT_EQ(std::string(e.what()), message);
      else
        EXPECT_EQ(std::string(e.what()), file + ": is a folder, not a MATLAB .mat file");
    }
  }
}

}  // namespace
}  // namespace wt
