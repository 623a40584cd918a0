// channels.h5: what WriteChannelsHdf5 writes, read back by h5py (Debian's, an independent
// reader) and by ReadChannelsHdf5; a file h5py wrote read by ReadChannelsHdf5; the errors.
#include "io/channels_hdf5.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "base/errors.h"
#include "cli/cli_test_support.h"
#include "cli/h5py_support.h"

namespace wt {
namespace {

using cli_test::ScratchDir;
namespace fs = std::filesystem;

uint64_t Bits(double x) { return std::bit_cast<uint64_t>(x); }

// Values with every bit of the mantissa in use (no 9-digit CSV keeps them).
std::vector<double> Ramp(size_t n, double scale) {
  std::vector<double> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = scale * std::sin(0.001 * static_cast<double>(i) + 0.1);
  return v;
}

struct Sample {
  std::vector<double> short_time, long_time;
  std::vector<Channel> short_channels, long_channels;
};

// A short group (contiguous) and one of two and a half chunks (chunked and compressed).
Sample MakeSample() {
  Sample s;
  s.short_time = Ramp(7, 1.0);
  s.short_channels = {{"contact_force", "N", Ramp(7, 1e5)}, {"penetration", "m", Ramp(7, 1e-4)}};
  const size_t n = kChannelsHdf5ChunkRows * 5 / 2;
  s.long_time = Ramp(n, 0.4);
  s.long_channels = {{"node71_accel", "m/s^2", Ramp(n, 3e3)},
                     {"node71_displacement", "m", Ramp(n, 1e-3)},
                     {"a_first_by_name", "m/s", Ramp(n, 0.5)}};
  return s;
}

void WriteSample(const fs::path& path, const Sample& s) {
  const std::vector<ChannelsHdf5GroupView> groups = {{"rail", s.long_time, s.long_channels},
                                                     {"contact", s.short_time, s.short_channels}};
  WriteChannelsHdf5(path, {"9.9.9", "sample case"}, groups);
}

void ExpectBitsEqual(const std::vector<double>& got, const std::vector<double>& want,
                     const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (size_t i = 0; i < want.size(); ++i)
    ASSERT_EQ(Bits(got[i]), Bits(want[i])) << what << " row " << i;
}

TEST(ChannelsHdf5, H5pyReadsTheLayoutUnitsAndEveryBit) {
  ScratchDir scratch("channels-h5");
  const fs::path file = scratch.path() / "channels.h5";
  const Sample s = MakeSample();
  WriteSample(file, s);
  const h5py_test::File h5 = h5py_test::ReadWithH5py(file, scratch.path());
  EXPECT_EQ(h5.attrs["wheeltrack_version"], "9.9.9");
  EXPECT_EQ(h5.attrs["case_name"], "sample case");
  EXPECT_EQ(h5.attrs["format_version"], kChannelsHdf5FormatVersion);
  ASSERT_EQ(h5.groups.size(), 2u);
  for (const auto& [name, time, channels] :
       {std::tuple{"rail", &s.long_time, &s.long_channels},
        std::tuple{"contact", &s.short_time, &s.short_channels}}) {
    const h5py_test::Group* group = h5.Find(name);
    ASSERT_NE(group, nullptr) << name;
    ASSERT_EQ(group->datasets.size(), channels->size() + 1) << name;
    const h5py_test::Dataset* t = group->Find("time");
    ASSERT_NE(t, nullptr) << name;
    EXPECT_EQ(t->unit, "s");
    ExpectBitsEqual(t->values, *time, std::string(name) + "/time");
    for (const Channel& c : *channels) {
      const h5py_test::Dataset* d = group->Find(c.name);
      ASSERT_NE(d, nullptr) << c.name;
      EXPECT_EQ(d->dtype, "float64");
      EXPECT_EQ(d->shape, std::vector<long>{static_cast<long>(time->size())});
      EXPECT_EQ(d->unit, c.unit) << c.name;
      ExpectBitsEqual(d->values, c.values, c.name);
      const bool long_one = time->size() >= kChannelsHdf5CompressedRows;
      EXPECT_EQ(d->chunk_rows, long_one ? static_cast<long>(kChannelsHdf5ChunkRows) : 0) << c.name;
      EXPECT_EQ(d->compression, long_one ? "gzip" : "") << c.name;
      EXPECT_EQ(d->compression_level, long_one ? kChannelsHdf5DeflateLevel : 0) << c.name;
      EXPECT_EQ(d->shuffle, long_one) << c.name;
    }
  }
}

TEST(ChannelsHdf5, ReadsBackInTheOrderWritten) {
  ScratchDir scratch("channels-h5-read");
  const fs::path file = scratch.path() / "channels.h5";
  const Sample s = MakeSample();
  WriteSample(file, s);
  const ChannelsHdf5Content content = ReadChannelsHdf5(file);
  EXPECT_EQ(content.info.wheeltrack_version, "9.9.9");
  EXPECT_EQ(content.info.case_name, "sample case");
  EXPECT_EQ(content.info.format_version, kChannelsHdf5FormatVersion);
  ASSERT_EQ(content.groups.size(), 2u);
  EXPECT_EQ(content.groups[0].name, "rail");  // creation order, not by name
  EXPECT_EQ(content.groups[1].name, "contact");
  const ChannelsHdf5Group& rail = content.groups[0];
  EXPECT_EQ(rail.time_unit, "s");
  ExpectBitsEqual(rail.time, s.long_time, "rail/time");
  ASSERT_EQ(rail.channels.size(), s.long_channels.size());
  for (size_t k = 0; k < s.long_channels.size(); ++k) {
    EXPECT_EQ(rail.channels[k].name, s.long_channels[k].name);  // a_first_by_name stays last
    EXPECT_EQ(rail.channels[k].unit, s.long_channels[k].unit);
    ExpectBitsEqual(rail.channels[k].values, s.long_channels[k].values, rail.channels[k].name);
  }
  EXPECT_NE(content.Find("contact"), nullptr);
  EXPECT_EQ(content.Find("track"), nullptr);
}

// A file of the same layout written by h5py (fixed-length string attributes, groups listed by
// name) reads back with its values.
TEST(ChannelsHdf5, ReadsAFileH5pyWrote) {
  ScratchDir scratch("channels-h5-h5py");
  const fs::path file = scratch.path() / "by_h5py.h5";
  h5py_test::RunPython(R"(import sys, h5py, numpy as np
with h5py.File(sys.argv[1], 'w') as f:
    f.attrs['wheeltrack_version'] = np.bytes_('0.1')
    f.attrs['case_name'] = 'from h5py'
    f.attrs['format_version'] = np.int64(1)
    g = f.create_group('vehicle')
    t = g.create_dataset('time', data=np.arange(5) * 0.1)
    t.attrs['unit'] = np.bytes_('s')
    d = g.create_dataset('wheel_position', data=np.arange(5, dtype=np.float32) / 3)
    d.attrs['unit'] = 'm'
)",
                       {file.string()}, scratch.path());
  const ChannelsHdf5Content content = ReadChannelsHdf5(file);
  EXPECT_EQ(content.info.wheeltrack_version, "0.1");
  EXPECT_EQ(content.info.case_name, "from h5py");
  ASSERT_EQ(content.groups.size(), 1u);
  const ChannelsHdf5Group& g = content.groups[0];
  EXPECT_EQ(g.time_unit, "s");
  ASSERT_EQ(g.time.size(), 5u);
  EXPECT_EQ(g.time[3], 3 * 0.1);
  ASSERT_EQ(g.channels.size(), 1u);
  EXPECT_EQ(g.channels[0].unit, "m");
  EXPECT_EQ(g.channels[0].values[2], static_cast<double>(2.0f / 3.0f));  // float32 widened
}

// The contract of an error: one line naming the file (and the object) and the reason, with
// nothing of HDF5's own error stack on stderr.
void ExpectOneLineError(const std::function<void()>& action, const std::string& file,
                        const std::string& part) {
  testing::internal::CaptureStderr();
  try {
    action();
    ADD_FAILURE() << "no error for " << part;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_EQ(what.rfind(file, 0), 0u) << what;
    EXPECT_NE(what.find(part), std::string::npos) << what;
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(ChannelsHdf5, FailuresAreOneLineErrors) {
  ScratchDir scratch("channels-h5-errors");
  const Sample s = MakeSample();
  const fs::path folder = scratch.path() / "a_folder";
  fs::create_directories(folder);
  ExpectOneLineError([&] { WriteSample(folder, s); }, folder.string(), "Is a directory");
  ExpectOneLineError([&] { WriteSample("/dev/full", s); }, "/dev/full", "No space left on device");
  const fs::path text = scratch.path() / "not.h5";
  cli_test::WriteFile(text, "time,x\n0,1\n");
  ExpectOneLineError([&] { ReadChannelsHdf5(text); }, text.string(), "not an HDF5 file");
  const fs::path no_time = scratch.path() / "no_time.h5";
  h5py_test::RunPython(R"(import sys, h5py
with h5py.File(sys.argv[1], 'w') as f:
    f.attrs['wheeltrack_version'] = '0.1'
    f.attrs['case_name'] = 'x'
    f.attrs['format_version'] = 1
    f.create_group('rail').create_dataset('x', data=[1.0, 2.0]).attrs['unit'] = 'm'
    g = f.create_group('track')
)",
                       {no_time.string()}, scratch.path());
  ExpectOneLineError([&] { ReadChannelsHdf5(no_time); }, no_time.string(), "/rail/time");
}

}  // namespace
}  // namespace wt
