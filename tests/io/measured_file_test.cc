// The .mat and HDF5 readers (io/measured_file.h) on files written by scipy.io.savemat and
// h5py (tests/io/write_measured_files.py): the same values as the CSV readers on the same data,
// and one InputError "file: variable: reason" per refused input.
#include "io/measured_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "base/errors.h"
#include "cli/cli_test_support.h"
#include "io/measured_files_support.h"

namespace wt {
namespace {

using cli_test::ScratchDir;
using measured_test::kSource;

const std::string kTwinCsv = (kSource / "data/calibration/twin-rail-accel.csv").string();
const std::string kHammerCsv = (kSource / "data/calibration/hammer-twin.csv").string();
// The CSV holds its times with 9 significant digits (io/trace_csv.cc); start_s + i / rate_hz
// differs from them by at most half a unit in the 9th digit of 0.034 s.
constexpr double kRateTimeTolerance = 1e-10;  // s

MeasuredTraceRequest Request(const std::string& file, const std::string& variable,
                             const std::string& time, const std::string& unit = "") {
  MeasuredTraceRequest r;
  r.file = file;
  r.time = time;
  r.channels.push_back({"s8", variable, unit});
  return r;
}

class MeasuredTrace : public ::testing::Test {
 protected:
  void SetUp() override { WT_WRITE_MEASURED_FILES_OR_SKIP("trace '" + kTwinCsv + "'", dir()); }
  std::string In(const std::string& name) const { return (dir() / name).string(); }
  const std::filesystem::path& dir() const { return scratch_.path(); }
  const Trace csv_ = ReadTraceCsv(kTwinCsv);

 private:
  ScratchDir scratch_{"measured-trace"};
};

TEST_F(MeasuredTrace, EveryWriterGivesTheCsvReadersValues) {
  const std::vector<MeasuredTraceRequest> requests = {
      Request(In("trace.mat"), "s8", "time", "m/s^2"),       // v5, a row vector
      Request(In("trace.mat"), "meas.s8", "time", "m/s^2"),  // a struct field, a column
      Request(In("trace_v5_compressed.mat"), "meas.s8", "time", "m/s^2"),  // v7 (zlib)
      Request(In("trace73.mat"), "s8", "time", "m/s^2"),                   // v7.3
      Request(In("trace73.mat"), "meas.s8", "time", "m/s^2"),
      Request(In("trace.h5"), "/sensors/s8", "/time"),  // the unit from the attribute
      Request(In("trace.h5"), "sensors/s8", "time", "m/s^2")};
  for (const MeasuredTraceRequest& r : requests) {
    SCOPED_TRACE(r.file + " " + r.channels[0].variable);
    const Trace trace = ReadMeasuredTrace(r);
    EXPECT_EQ(trace.file, r.file);
    EXPECT_EQ(trace.time, csv_.time);
    ASSERT_EQ(trace.channels.size(), 1u);
    EXPECT_EQ(trace.channels[0].name, "s8");
    EXPECT_EQ(trace.channels[0].unit, "m/s^2");
    EXPECT_EQ(trace.channels[0].values, csv_.channels[0].values);
  }
}

TEST_F(MeasuredTrace, ConvertsOtherNumericClasses) {
  const Trace single = ReadMeasuredTrace(Request(In("trace.mat"), "meas_single.s8", "time", "g"));
  const Trace integers = ReadMeasuredTrace(Request(In("trace.h5"), "/as_int32/s8", "/time", "N"));
  ASSERT_EQ(single.channels[0].values.size(), csv_.time.size());
  ASSERT_EQ(integers.channels[0].values.size(), csv_.time.size());
  for (size_t i = 0; i < csv_.time.size(); ++i) {
    const double x = csv_.channels[0].values[i];
    EXPECT_EQ(single.channels[0].values[i], static_cast<double>(static_cast<float>(x)));
    EXPECT_EQ(integers.channels[0].values[i], std::nearbyint(x));  // numpy rounds half to even
  }
}

TEST_F(MeasuredTrace, TimeFromTheRateAndStartAttributes) {
  const Trace trace = ReadMeasuredTrace(Request(In("trace.h5"), "/rated/s8", ""));
  EXPECT_EQ(trace.channels[0].unit, "m/s^2");  // the fixed-length `units` attribute
  EXPECT_EQ(trace.channels[0].values, csv_.channels[0].values);
  ASSERT_EQ(trace.time.size(), csv_.time.size());
  for (size_t i = 0; i < csv_.time.size(); ++i)
    EXPECT_NEAR(trace.time[i], csv_.time[i], kRateTimeTolerance);
  // The spec's rate in a .mat file, which has no attributes: t_i = start_s + i / rate_hz.
  MeasuredTraceRequest r = Request(In("trace.mat"), "s8", "", "m/s^2");
  r.rate_hz = 1000.0;
  r.start_s = -0.5;
  const Trace rated = ReadMeasuredTrace(r);
  EXPECT_EQ(rated.time[0], -0.5);
  EXPECT_EQ(rated.time[10], -0.5 + 10 / 1000.0);
}

TEST_F(MeasuredTrace, OneColumnMappedTwiceIsReadOnceFromOneVariable) {
  MeasuredTraceRequest r = Request(In("trace.h5"), "/sensors/s8", "/time");
  r.channels.push_back(r.channels[0]);  // two outputs of one channel, as a spec may map
  EXPECT_EQ(ReadMeasuredTrace(r).channels.size(), 1u);
  r.channels[1].variable = "/rated/s8";
  try {
    ReadMeasuredTrace(r);
    ADD_FAILURE() << "one channel read from two datasets";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              r.file + ": /rated/s8: the channel 's8' is already read from '/sensors/s8'");
  }
}

TEST_F(MeasuredTrace, CsvGoesToTheCsvReader) {
  MeasuredTraceRequest r = Request(kTwinCsv, "ignored", "");
  const Trace trace = ReadMeasuredTrace(r);
  EXPECT_EQ(trace.time, csv_.time);
  EXPECT_EQ(trace.channels[0].values, csv_.channels[0].values);
}

TEST(MeasuredFrf, MatAndHdf5GiveTheCsvReadersValues) {
  ScratchDir scratch("measured-frf");
  WT_WRITE_MEASURED_FILES_OR_SKIP("frf '" + kHammerCsv + "'", scratch.path());
  const std::vector<std::string> written =
      cli_test::Lines(cli_test::ReadFile(scratch.path() / "frf_id.txt"));
  ASSERT_EQ(written.size(), 2u);
  const FrfTable csv = ReadFrfCsv(kHammerCsv);
  const FrfSeries* expected = csv.Find(written[0]);
  ASSERT_NE(expected, nullptr);
  MeasuredFrfRequest mat;
  mat.file = (scratch.path() / "frf.mat").string();
  mat.id = written[0];
  mat.variable = "H";
  mat.frequency = "f";
  mat.unit = written[1];
  MeasuredFrfRequest h5;
  h5.file = (scratch.path() / "frf.h5").string();
  h5.id = written[0];
  h5.variable = "/hammer/H";
  h5.frequency = "/frequency";
  for (const MeasuredFrfRequest& r : {mat, h5}) {
    SCOPED_TRACE(r.file);
    const FrfTable table = ReadMeasuredFrf(r);
    EXPECT_EQ(table.frequency_hz, csv.frequency_hz);
    ASSERT_EQ(table.series.size(), 1u);
    EXPECT_EQ(table.series[0].id, written[0]);
    EXPECT_EQ(table.series[0].unit, expected->unit);
    EXPECT_EQ(table.series[0].values, expected->values);
  }
  MeasuredFrfRequest real = h5;
  real.variable = "/frequency";
  real.frequency = "/frequency";
  try {
    ReadMeasuredFrf(real);
    ADD_FAILURE() << "a real dataset was read as a complex FRF";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              h5.file + ": /frequency: real numbers, expected a complex FRF ({r, i} compound)");
  }
}

}  // namespace
}  // namespace wt
