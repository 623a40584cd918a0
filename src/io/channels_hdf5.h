// A run's channels in one HDF5 file (channels.h5, output.format = "csv+hdf5" or "hdf5"): one
// group per channel CSV ("/rail", "/track", ...), each with its own `time` dataset and one
// float64 dataset per channel named by its CSV label, every dataset with a `unit` attribute;
// the root holds the wheeltrack version, the case name and the layout's format_version.
// Layout: docs/user-guide.md, "The run folder".
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "io/run_folder.h"

namespace wt {

inline constexpr const char* kChannelsHdf5File = "channels.h5";
inline constexpr int kChannelsHdf5FormatVersion = 1;

// One group of the file: a CSV's time column and channels (every channel as long as `time`).
struct ChannelsHdf5GroupView {
  std::string name;  // "rail": the CSV's stem
  std::span<const double> time;
  std::span<const Channel> channels;
};

// The root attributes.
struct ChannelsHdf5Info {
  std::string wheeltrack_version;
  std::string case_name;
  int format_version = kChannelsHdf5FormatVersion;
};

// Writes `path` (created or truncated) with `groups` in order. A dataset of at least
// kChannelsHdf5CompressedRows rows is chunked (kChannelsHdf5ChunkRows, or its length when
// shorter), shuffled and deflated; a shorter one is contiguous.
// The file is assembled in memory (its compressed size; twice that while it is copied out) and
// written whole. Throws InputError naming the file (and the object) and the reason: HDF5's, or
// the system's ("No space left on device").
void WriteChannelsHdf5(const std::filesystem::path& path, const ChannelsHdf5Info& info,
                       std::span<const ChannelsHdf5GroupView> groups);

// One column of a table file (a study's sweep.h5): float64 values (NaN where the table is
// empty) or, for a column of words (status, error, a text key), UTF-8 strings.
struct Hdf5TableColumn {
  std::string name;
  std::vector<double> numbers;     // a numeric column
  std::vector<std::string> texts;  // a text column (when `numbers` is empty)
  std::string unit;                // of a numeric column ("" = none)
};

// Writes `path` with the root attributes of `info` and one group `group` holding a dataset
// per column, in order (compressed as the channels' are; strings as variable-length UTF-8).
// Every column must have the same number of rows. Throws InputError as WriteChannelsHdf5.
void WriteTableHdf5(const std::filesystem::path& path, const ChannelsHdf5Info& info,
                    const std::string& group, std::span<const Hdf5TableColumn> columns);

// Rows of one chunk: 64 Ki doubles, 512 KiB.
inline constexpr size_t kChannelsHdf5ChunkRows = 65536;
// The shortest dataset compressed (8 KiB): below it, the chunk index costs more than it saves.
inline constexpr size_t kChannelsHdf5CompressedRows = 1024;
// Deflate level: levels 1 to 4 give files within 2 % of each other on the paper case, level 1
// is the fastest (docs/user-guide.md, "channels.h5").
inline constexpr int kChannelsHdf5DeflateLevel = 1;

// A group read back: its time and its channels in the order they were written.
struct ChannelsHdf5Group {
  std::string name;
  std::string time_unit;
  std::vector<double> time;
  std::vector<Channel> channels;
};

struct ChannelsHdf5Content {
  ChannelsHdf5Info info;
  std::vector<ChannelsHdf5Group> groups;  // in the order they were written

  const ChannelsHdf5Group* Find(const std::string& name) const;
};

// Reads a file WriteChannelsHdf5 wrote. Throws InputError naming the file (and the object) when
// it is not one: not HDF5, a missing attribute or `time`, a dataset that is not 1-D float64 or
// not as long as the group's time.
ChannelsHdf5Content ReadChannelsHdf5(const std::filesystem::path& path);

}  // namespace wt
