// Measured traces for calibration: CSV files with a time column and one or more channels.
//
// Format:
//   time [s],rail_acc [m/s^2],wheel_acc [g],force [N]
//   0,0.125,-0.01,71250
//   0.0001,0.131,-0.012,71304
//
// The first line is the header: comma-separated "name [unit]" fields. The first column must be
// the time, named time, with unit s ("time [s]"; the unit may be left out for the time column
// only). Every other column is a channel with a unit from: s, m, m/s, m/s^2, g, N, N/m, rad, -
// ("-" for a dimensionless channel). Then one row of numbers per sample, with strictly increasing
// times; at least 2 rows. Accepted: a UTF-8 byte order mark, LF or CRLF line ends, spaces or tabs
// around fields, names and units, a leading '+' on numbers, empty lines at the end of the file.
// Not supported: quoted fields, comments, empty values.
//
// Every error is an InputError(file + ":" + line, where, reason) on one line, where `where` is
// the column name (or "header" for a header line error that no column name locates). The reader
// streams: it refuses a file with more than `max_rows` data rows when it reads row max_rows + 1,
// without reading the rest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace wt {

struct TraceChannel {
  std::string name;
  std::string unit;            // one of s, m, m/s, m/s^2, g, N, N/m, rad, -
  std::vector<double> values;  // one per time sample
};

struct Trace {
  std::string file;                    // the path (or the name given to ParseTraceCsv)
  std::vector<double> time;            // s, strictly increasing, at least 2 samples
  std::vector<TraceChannel> channels;  // in header order, without the time column

  // The channel called `name`, or nullptr.
  const TraceChannel* Find(const std::string& name) const;
};

struct TraceCsvOptions {
  // Files with more data rows are refused with an InputError (after reading max_rows + 1 rows).
  size_t max_rows = 5'000'000;
  // ReadTraceCsv refuses a file larger than this (bytes, from stat(), before reading it).
  std::uintmax_t max_file_bytes = std::uintmax_t{2} << 30;  // 2 GiB
};

// Longest accepted line in bytes (header or row); longer lines are refused before they are
// buffered whole.
inline constexpr size_t kTraceCsvMaxLineBytes = size_t{1} << 20;

// Reads a trace file, line by line. Throws InputError, also (checked with stat() before the
// file is opened) for anything but a regular file (a FIFO, a device such as /dev/zero, a
// socket: none is opened, so none can block) and a file above max_file_bytes.
Trace ReadTraceCsv(const std::string& path, const TraceCsvOptions& options = {});

// The same from an in-memory buffer (for tests and fuzzing); `name` is used in messages and as
// Trace::file.
Trace ParseTraceCsv(std::string_view text, const std::string& name,
                    const TraceCsvOptions& options = {});

}  // namespace wt
