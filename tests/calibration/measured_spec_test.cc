// The spec keys of the measured data formats (calibration/core/spec.h, docs/calibration.md
// "Measured data formats"): the format from the extension, the keys of each format, and what
// reaches the readers of io/measured_file.h.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "base/errors.h"
#include "core/spec.h"

namespace wt::calib {
namespace {

// Loads a spec of one [[trace]] (file and keys `trace`, channel keys `channel`) and `frf`.
CalibrationSpec Load(const std::string& trace, const std::string& channel,
                     const std::string& frf = "") {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("wheeltrack-measured-spec-" + std::to_string(getpid()) + ".toml");
  std::ofstream(path) << "format_version = 1\nbase_case = \"case.toml\"\n"
                      << "[[parameter]]\nkey = \"wheel.defect.depth\"\ninitial = 0.001\n"
                      << "lower = 0.0005\nupper = 0.002\n"
                      << "[[trace]]\n"
                      << trace << "\n[[trace.channel]]\ncolumn = \"s8\"\n"
                      << "output = \"rail_accel\"\nnode = 71\n"
                      << channel << "\n"
                      << frf;
  struct Remove {
    std::filesystem::path p;
    ~Remove() { std::filesystem::remove(p); }
  } remove{path};
  return LoadCalibrationSpec(path.string());
}

std::string ErrorOf(const std::string& trace, const std::string& channel,
                    const std::string& frf = "") {
  try {
    Load(trace, channel, frf);
  } catch (const InputError& e) {
    return e.where() + ": " + e.reason();
  }
  return "accepted";
}

TEST(MeasuredSpec, FormatFromTheExtensionAndTheRequests) {
  const CalibrationSpec spec =
      Load("file = \"run.MAT\"\nrate_hz = 25600\nstart_s = -0.01",
           "variable = \"meas.s8\"\nunit = \"m/s^2\"",
           "[[frf]]\nfile = \"h.hdf5\"\nexcite = \"rail:node=10\"\nrespond = \"rail:node=10\"\n"
           "frequency = \"/f\"\nvariable = \"/H\"\nunit = \"m/N\"");
  const TraceSpec& t = spec.traces[0];
  EXPECT_EQ(t.format, MeasuredFormat::kAuto) << "the spec keeps auto; the request resolves it";
  const MeasuredTraceRequest r = TraceRequestOf(t);
  EXPECT_EQ(r.file, t.file);
  EXPECT_EQ(r.format, MeasuredFormat::kMat);
  EXPECT_EQ(r.time, "");
  EXPECT_EQ(r.rate_hz, 25600.0);
  EXPECT_EQ(r.start_s, -0.01);
  ASSERT_EQ(r.channels.size(), 1u);
  EXPECT_EQ(r.channels[0].name, "s8");
  EXPECT_EQ(r.channels[0].variable, "meas.s8");
  EXPECT_EQ(r.channels[0].unit, "m/s^2");
  const MeasuredFrfRequest f = FrfRequestOf(spec.frfs[0]);
  EXPECT_EQ(f.format, MeasuredFormat::kHdf5);
  EXPECT_EQ(f.frequency, "/f");
  EXPECT_EQ(f.variable, "/H");
  EXPECT_EQ(f.unit, "m/N");
  EXPECT_EQ(f.id, "");
  // A CSV spec as before: format csv, nothing else set; any other extension is a CSV too.
  const CalibrationSpec csv = Load("file = \"trace.csv\"", "");
  EXPECT_EQ(TraceRequestOf(csv.traces[0]).format, MeasuredFormat::kCsv);
  EXPECT_EQ(TraceRequestOf(Load("file = \"run12.txt\"", "").traces[0]).format,
            MeasuredFormat::kCsv);
  EXPECT_EQ(Load("file = \"trace.dat\"\nformat = \"hdf5\"\ntime = \"/t\"", "").traces[0].format,
            MeasuredFormat::kHdf5);
}

TEST(MeasuredSpec, KeysOfTheOtherFormatAndConflictsAreRefused) {
  EXPECT_EQ(ErrorOf("file = \"trace.csv\"\nrate_hz = 100", ""),
            "trace[0].rate_hz: only for .mat and HDF5 files (a CSV has its time column)");
  EXPECT_EQ(ErrorOf("file = \"trace.csv\"", "unit = \"g\""),
            "trace[0].channel.s8: unit is only for .mat and HDF5 files (a CSV names its columns "
            "and units in its header)");
  EXPECT_EQ(ErrorOf("file = \"t.h5\"\ntime = \"/t\"\nrate_hz = 100", ""),
            "trace[0].rate_hz: give either time (a time vector) or rate_hz and start_s, not both");
  EXPECT_EQ(ErrorOf("file = \"t.h5\"\nrate_hz = 0", ""), "trace[0].rate_hz: must be > 0, got 0");
  // Any other extension is a CSV (as before the other formats): its keys are refused for it.
  EXPECT_EQ(ErrorOf("file = \"t.txt\"\ntime = \"/t\"", ""),
            "trace[0].time: only for .mat and HDF5 files (a CSV has its time column)");
  const std::string frf =
      "[[frf]]\nfile = \"h.mat\"\nexcite = \"rail:node=10\"\n"
      "respond = \"rail:node=10\"\n";
  EXPECT_EQ(ErrorOf("file = \"trace.csv\"", "", frf + "variable = \"H\""),
            "frf[0].frequency: a .mat or HDF5 FRF needs the frequency vector's variable or "
            "dataset");
  EXPECT_EQ(ErrorOf("file = \"trace.csv\"", "", frf + "frequency = \"f\""),
            "frf[0].variable: name the FRF's variable or dataset");
  EXPECT_EQ(ErrorOf("file = \"trace.csv\"", "",
                    "[[frf]]\nfile = \"h.csv\"\nexcite = \"rail:node=10\"\nrespond = "
                    "\"rail:node=10\"\nfrequency = \"f\""),
            "frf[0].frequency: only for .mat and HDF5 files (a CSV names its columns and units)");
}

}  // namespace
}  // namespace wt::calib
