// Trace CSV reader: the accepted format (BOM, CRLF, spaces), exact values, the streaming file
// reader, and one InputError (file:line, column, reason) per bad input in data/bad/traces/.
#include "io/trace_csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "base/errors.h"
#include "io/fifo_support.h"

namespace wt {
namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = WHEELTRACK_SOURCE_DIR;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// A scratch file, removed at the end of the test.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& text)
      : path_(fs::temp_directory_path() /
              ("wheeltrack-trace-test-" + std::to_string(getpid()) + "-" + name)) {
    std::ofstream out(path_, std::ios::binary);
    out << text;
  }
  ~TempFile() { fs::remove(path_); }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

InputError ParseErrorOf(const std::string& text, const TraceCsvOptions& options = {}) {
  try {
    ParseTraceCsv(text, "trace.csv", options);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", "", "");
}

InputError ReadErrorOf(const std::string& path, const TraceCsvOptions& options = {}) {
  try {
    ReadTraceCsv(path, options);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << path;
  return InputError("", "", "");
}

TEST(TraceCsvTest, ReadsFileWithBomCrlfSpacesAndTrailingEmptyLine) {
  const std::string path = kSourceDir + "/data/traces/bom_crlf.csv";
  const Trace trace = ReadTraceCsv(path);
  EXPECT_EQ(trace.file, path);
  EXPECT_EQ(trace.time, (std::vector<double>{0, 0.001, 0.002}));
  ASSERT_EQ(trace.channels.size(), 2u);
  EXPECT_EQ(trace.channels[0].name, "rail_acc");
  EXPECT_EQ(trace.channels[0].unit, "m/s^2");
  EXPECT_EQ(trace.channels[0].values, (std::vector<double>{0.5, 1.5e-3, -0.0}));
  EXPECT_TRUE(std::signbit(trace.channels[0].values[2]));
  EXPECT_EQ(trace.channels[1].name, "wheel_acc");
  EXPECT_EQ(trace.channels[1].unit, "g");
  EXPECT_EQ(trace.channels[1].values, (std::vector<double>{-0.25, 2, 100}));

  // The in-memory parser reads the same.
  const Trace parsed = ParseTraceCsv(ReadBytes(path), "mem");
  EXPECT_EQ(parsed.file, "mem");
  EXPECT_EQ(parsed.time, trace.time);
  EXPECT_EQ(parsed.channels[1].values, trace.channels[1].values);
}

TEST(TraceCsvTest, ReadsSampleTrace) {
  const Trace trace = ReadTraceCsv(kSourceDir + "/data/traces/sample.csv");
  EXPECT_EQ(trace.time.size(), 40u);
  ASSERT_EQ(trace.channels.size(), 4u);
  for (const TraceChannel& channel : trace.channels)
    EXPECT_EQ(channel.values.size(), trace.time.size()) << channel.name;
  EXPECT_EQ(trace.channels[2].name, "contact_force");
  EXPECT_EQ(trace.channels[2].unit, "N");
  EXPECT_EQ(trace.channels[2].values[0], 71250);
  EXPECT_EQ(trace.Find("rail_disp")->unit, "m");
}

TEST(TraceCsvTest, LfWithoutFinalNewlineAndTimeWithoutUnit) {
  const Trace trace = ParseTraceCsv("time,x [m]\n0,1\n1,2", "t.csv");
  EXPECT_EQ(trace.time, (std::vector<double>{0, 1}));
  EXPECT_EQ(trace.channels[0].values, (std::vector<double>{1, 2}));
}

TEST(TraceCsvTest, AcceptsEveryAllowedUnit) {
  const Trace trace = ParseTraceCsv(
      "time [s],a [s],b [m],c [m/s],d [m/s^2],e [g],f [N],g [N/m],h [rad],i [-]\n"
      "0,1,2,3,4,5,6,7,8,9\n1,1,2,3,4,5,6,7,8,9\n",
      "units.csv");
  ASSERT_EQ(trace.channels.size(), 9u);
  EXPECT_EQ(trace.channels[8].unit, "-");
  EXPECT_EQ(trace.channels[8].values[1], 9);
}

TEST(TraceCsvTest, FindReturnsTheChannelOrNull) {
  const Trace trace = ParseTraceCsv("time [s],a [m],b [N]\n0,1,2\n1,3,4\n", "t.csv");
  ASSERT_NE(trace.Find("b"), nullptr);
  EXPECT_EQ(trace.Find("b")->unit, "N");
  EXPECT_EQ(trace.Find("b")->values, (std::vector<double>{2, 4}));
  EXPECT_EQ(trace.Find("time"), nullptr);
  EXPECT_EQ(trace.Find("c"), nullptr);
}

// Values written with %.17g read back bit for bit, through both readers; the file is several
// read chunks long, so lines cross chunk boundaries.
TEST(TraceCsvTest, ValuesRoundTripExactly) {
  std::mt19937_64 random(20240611);
  std::vector<double> specials = {0.0,
                                  -0.0,
                                  0.1,
                                  1.0 / 3,
                                  -2.5e-7,
                                  std::numeric_limits<double>::max(),
                                  -std::numeric_limits<double>::max(),
                                  std::numeric_limits<double>::min(),
                                  std::numeric_limits<double>::denorm_min(),
                                  std::numeric_limits<double>::epsilon(),
                                  9007199254740993.0};
  const int rows = 40'000;
  std::vector<double> time, a, b;
  std::string text = "time [s],a [m],b [N]\n";
  char line[128];
  for (int i = 0; i < rows; ++i) {
    time.push_back(i * 1.0e-4 + std::ldexp(static_cast<double>(random() >> 40), -60));
    double x;
    do {  // any finite double, from its bits
      x = std::bit_cast<double>(static_cast<uint64_t>(random()));
    } while (!std::isfinite(x));
    a.push_back(i < static_cast<int>(specials.size()) ? specials[i] : x);
    b.push_back(std::uniform_real_distribution<double>(-1e5, 1e5)(random));
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", time.back(), a.back(), b.back());
    text += line;
  }
  TempFile file("round-trip.csv", text);
  for (const Trace& trace : {ReadTraceCsv(file.path()), ParseTraceCsv(text, "mem")}) {
    ASSERT_EQ(trace.time.size(), static_cast<size_t>(rows));
    for (int i = 0; i < rows; ++i) {
      ASSERT_EQ(std::bit_cast<uint64_t>(trace.time[i]), std::bit_cast<uint64_t>(time[i])) << i;
      ASSERT_EQ(std::bit_cast<uint64_t>(trace.channels[0].values[i]), std::bit_cast<uint64_t>(a[i]))
          << i;
      ASSERT_EQ(std::bit_cast<uint64_t>(trace.channels[1].values[i]), std::bit_cast<uint64_t>(b[i]))
          << i;
    }
  }
}

// One bad file, and where its error must point.
struct BadTrace {
  std::string file;    // in data/bad/traces/
  int line;            // the line in "file:line"
  std::string where;   // column name or "header"
  std::string reason;  // a part of the reason
};

std::ostream& operator<<(std::ostream& out, const BadTrace& bad) { return out << bad.file; }

class TraceCsvBadFileTest : public ::testing::TestWithParam<BadTrace> {};

TEST_P(TraceCsvBadFileTest, GivesInputErrorAtLineAndColumn) {
  const BadTrace& bad = GetParam();
  const std::string path = kSourceDir + "/data/bad/traces/" + bad.file;
  ASSERT_TRUE(fs::exists(path)) << path;
  const InputError error = ReadErrorOf(path);
  EXPECT_EQ(error.source(), path + ":" + std::to_string(bad.line)) << error.what();
  EXPECT_EQ(error.where(), bad.where) << error.what();
  EXPECT_TRUE(Contains(error.reason(), bad.reason)) << error.what();
  // One line, printable.
  for (const char c : std::string(error.what())) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << error.what();

  // The in-memory parser gives the same error.
  const InputError parsed = ParseErrorOf(ReadBytes(path));
  EXPECT_EQ(parsed.source(), "trace.csv:" + std::to_string(bad.line));
  EXPECT_EQ(parsed.where(), error.where());
  EXPECT_EQ(parsed.reason(), error.reason());
}

INSTANTIATE_TEST_SUITE_P(
    TraceCsv, TraceCsvBadFileTest,
    ::testing::Values(
        BadTrace{"empty.csv", 1, "header", "the file is empty"},
        BadTrace{"whitespace_only.csv", 1, "header", "the file is empty"},
        BadTrace{"binary.csv", 3, "force", "binary (NUL byte)"},
        BadTrace{"binary_header.csv", 3, "header", "binary (NUL byte)"},
        BadTrace{"header_not_first_line.csv", 1, "header", "the first line is empty"},
        BadTrace{"missing_column_name.csv", 1, "header", "column 2 has no name"},
        BadTrace{"unit_without_name.csv", 1, "header", "column 2 has no name (\"[m/s^2]\")"},
        BadTrace{"duplicate_column.csv", 1, "force", "duplicate column name (columns 2 and 3)"},
        BadTrace{"first_column_not_time.csv", 1, "header",
                 "the first column must be the time, \"time [s]\", not \"force [N]\""},
        BadTrace{"time_unit_not_seconds.csv", 1, "time",
                 "the unit of the time column must be s, not \"ms\""},
        BadTrace{"missing_unit.csv", 1, "force", "no unit"},
        BadTrace{"unknown_unit.csv", 1, "force",
                 "unknown unit \"kN\"; allowed: s, m, m/s, m/s^2, g, N, N/m, rad, -"},
        BadTrace{"unclosed_unit.csv", 1, "force", "not closed by ']'"},
        BadTrace{"quoted_header.csv", 1, "header", "quoted names are not supported"},
        BadTrace{"only_time_column.csv", 1, "header", "no channel"},
        BadTrace{"cr_only_line_ends.csv", 1, "header", "line ends must be LF or CRLF"},
        BadTrace{"missing_value.csv", 4, "accel",
                 "missing value: the row has 2 values, the header names 3 columns"},
        BadTrace{"extra_value.csv", 3, "header",
                 "the row has 4 values, but the header names only 3 columns"},
        BadTrace{"empty_value.csv", 3, "force", "empty value"},
        BadTrace{"text_in_number.csv", 5, "force", "not a number: \"12.5kN\""},
        BadTrace{"nan_value.csv", 3, "accel", "NaN and infinite values are not allowed: \"nan\""},
        BadTrace{"inf_value.csv", 3, "force", "NaN and infinite values are not allowed: \"-inf\""},
        BadTrace{"out_of_range_value.csv", 3, "accel", "out of the range of a double: \"1e400\""},
        BadTrace{"time_unsorted.csv", 4, "time",
                 "time 0.001 is before the time 0.002 of line 3; times must be strictly "
                 "increasing"},
        BadTrace{"time_duplicate.csv", 4, "time", "time 0.001 repeats the time 0.001 of line 3"},
        BadTrace{"blank_line_inside.csv", 3, "time", "empty line inside the data"},
        BadTrace{"header_only.csv", 1, "time", "no data rows; a trace needs at least 2"},
        BadTrace{"one_row.csv", 2, "time", "only 1 data row; a trace needs at least 2"},
        // Once "text after the unit in the header", which did not say what was wrong.
        BadTrace{"semicolon_separated.csv", 1, "header", "looks semicolon-separated"}),
    [](const ::testing::TestParamInfo<BadTrace>& info) {
      std::string name = info.param.file.substr(0, info.param.file.find('.'));
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

// Every fixture in data/bad/traces/ is in the table above.
TEST(TraceCsvTest, EveryBadFixtureIsChecked) {
  size_t fixtures = 0;
  for (const auto& entry : fs::directory_iterator(kSourceDir + "/data/bad/traces"))
    if (entry.path().extension() == ".csv") ++fixtures;
  EXPECT_EQ(fixtures, 29u);
}

TEST(TraceCsvTest, QuotesTextAndEscapesControlBytes) {
  const InputError error = ParseErrorOf("time [s],a [m]\n0,1\n1,x\x01y\"\\\n");
  EXPECT_EQ(error.source(), "trace.csv:3");
  EXPECT_EQ(error.where(), "a");
  EXPECT_EQ(error.reason(), "not a number: \"x\\x01y\\x22\\x5c\"");
  // A column name from the file stays as written in `where`, not in the reason.
  const InputError name = ParseErrorOf("time [s],f\xc3\xb6rce\n0,1\n1,2\n");
  EXPECT_EQ(name.source(), "trace.csv:1");
  EXPECT_EQ(name.where(), "f\xc3\xb6rce");
  EXPECT_TRUE(name.reason().starts_with("no unit")) << name.what();
  for (const char c : name.reason()) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << name.reason();
  // Long text is cut.
  const InputError long_text = ParseErrorOf("time [s],a [m]\n0," + std::string(1000, 'z') + "\n");
  EXPECT_EQ(long_text.reason(), "not a number: \"" + std::string(40, 'z') + "...\"");
}

TEST(TraceCsvTest, NumberSyntax) {
  // A leading '+', exponents, surrounding tabs.
  const Trace trace = ParseTraceCsv("time [s],a [m]\n+0,\t+1e3\t\n1E-3,-.5\n", "t.csv");
  EXPECT_EQ(trace.time, (std::vector<double>{0, 1e-3}));
  EXPECT_EQ(trace.channels[0].values, (std::vector<double>{1000, -0.5}));
  for (const std::string bad : {"+-1", "1.5e", "0x10", "1,5;", "--1", "+", "1 2", "infinity"}) {
    const InputError error = ParseErrorOf("time [s],a [m]\n0,1\n1," + bad + "\n");
    EXPECT_EQ(error.source(), "trace.csv:3") << bad;
    EXPECT_TRUE(error.where() == "a" || error.where() == "header") << bad << ": " << error.what();
  }
}

TEST(TraceCsvTest, RefusesMoreThanMaxRowsWithoutReadingFurther) {
  TraceCsvOptions options;
  options.max_rows = 1000;
  std::string text = "time [s],a [m]\n";
  for (int i = 0; i < 1000; ++i) text += std::to_string(i) + ",1\n";
  // Exactly max_rows rows: accepted.
  EXPECT_EQ(ParseTraceCsv(text, "t.csv", options).time.size(), 1000u);
  // One more row: refused at that row (line 1002), before the binary garbage after it is read.
  text += "1000,1\n";
  text += std::string("\0\0\0garbage\n", 11);
  TempFile file("too-many-rows.csv", text);
  for (const InputError& error : {ReadErrorOf(file.path(), options), ParseErrorOf(text, options)}) {
    EXPECT_TRUE(error.source().ends_with(":1002")) << error.what();
    EXPECT_EQ(error.where(), "time");
    EXPECT_TRUE(Contains(error.reason(), "more than 1000 data rows")) << error.what();
    EXPECT_TRUE(Contains(error.reason(), "TraceCsvOptions::max_rows")) << error.what();
  }
}

// The default limit: a file of 5'000'001 rows is refused at its last row, streaming (a few
// hundred ms in a release build).
TEST(TraceCsvTest, RefusesFileAboveDefaultLimit) {
  const size_t rows = TraceCsvOptions{}.max_rows + 1;
  const fs::path path = fs::temp_directory_path() /
                        ("wheeltrack-trace-test-" + std::to_string(getpid()) + "-default.csv");
  {
    std::FILE* out = std::fopen(path.c_str(), "wb");
    ASSERT_NE(out, nullptr);
    std::fputs("time [s],a [m]\n", out);
    for (size_t i = 0; i < rows; ++i) std::fprintf(out, "%zu,0\n", i);
    std::fclose(out);
  }
  const auto start = std::chrono::steady_clock::now();
  const InputError error = ReadErrorOf(path.string());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fs::remove(path);
  EXPECT_EQ(error.source(), path.string() + ":" + std::to_string(rows + 1));
  EXPECT_TRUE(Contains(error.reason(), "more than 5000000 data rows")) << error.what();
  RecordProperty("refusal_seconds", std::to_string(seconds));
}

TEST(TraceCsvTest, RefusesOverlongLines) {
  const std::string header_only(kTraceCsvMaxLineBytes + 1, 'a');
  TempFile header_file("long-header.csv", header_only);
  for (const InputError& error : {ReadErrorOf(header_file.path()), ParseErrorOf(header_only)}) {
    EXPECT_TRUE(error.source().ends_with(":1")) << error.what();
    EXPECT_EQ(error.where(), "header");
    EXPECT_TRUE(Contains(error.reason(), "line longer than")) << error.what();
  }
  // A long line of NUL bytes (/dev/zero) is binary.
  const std::string zeros(2 * kTraceCsvMaxLineBytes, '\0');
  TempFile zero_file("zeros.csv", zeros);
  for (const InputError& error : {ReadErrorOf(zero_file.path()), ParseErrorOf(zeros)}) {
    EXPECT_TRUE(error.source().ends_with(":1")) << error.what();
    EXPECT_TRUE(Contains(error.reason(), "binary")) << error.what();
  }
  const std::string row = "time [s],a [m]\n0,1\n1," + std::string(kTraceCsvMaxLineBytes, '1');
  TempFile row_file("long-row.csv", row);
  for (const InputError& error : {ReadErrorOf(row_file.path()), ParseErrorOf(row)}) {
    EXPECT_TRUE(error.source().ends_with(":3")) << error.what();
    EXPECT_TRUE(Contains(error.reason(), "line longer than")) << error.what();
  }
}

TEST(TraceCsvTest, MissingFileAndFolder) {
  const InputError missing = ReadErrorOf("/nonexistent/trace.csv");
  EXPECT_EQ(missing.source(), "/nonexistent/trace.csv");
  EXPECT_TRUE(Contains(missing.reason(), "cannot open")) << missing.what();
  const InputError folder = ReadErrorOf(fs::temp_directory_path().string());
  EXPECT_TRUE(Contains(folder.reason(), "folder")) << folder.what();
}

// A FIFO as a trace file once blocked calibrate forever: refused from stat() alone, at once.
TEST(TraceCsvTest, RefusesAFifoWithoutOpeningIt) {
  const test::ScratchFifo fifo("trace.csv");
  InputError error("", "", "");
  const double seconds = test::SecondsOfCallOn(fifo, [&] { error = ReadErrorOf(fifo.path()); });
  EXPECT_LT(seconds, 1.0);
  EXPECT_EQ(error.source(), fifo.path());
  EXPECT_EQ(error.reason(), "is a FIFO (named pipe), not a regular CSV file");
}

// /dev/zero is a device: refused before it is opened, not after a 1 MiB line of NUL bytes.
TEST(TraceCsvTest, RefusesADeviceBeforeReadingIt) {
  const InputError error = ReadErrorOf("/dev/zero");
  EXPECT_EQ(error.source(), "/dev/zero");
  EXPECT_EQ(error.reason(), "is a device, not a regular CSV file");
}

// A file above max_file_bytes is refused from its size before a line is read (the default
// limit is 2 GiB; here one byte less than a well-formed file).
TEST(TraceCsvTest, RefusesAFileAboveMaxFileBytesFromItsSize) {
  std::string text = "time [s],a [m]\n";
  for (int i = 0; i < 100; ++i) text += std::to_string(i) + ",0\n";
  TraceCsvOptions options;
  options.max_file_bytes = text.size() - 1;
  TempFile file("large.csv", text);
  const InputError error = ReadErrorOf(file.path(), options);
  EXPECT_EQ(error.source(), file.path());  // no line: nothing was read
  EXPECT_EQ(error.reason(),
            "the file has " + std::to_string(text.size()) + " bytes, more than the limit of " +
                std::to_string(text.size() - 1) + " for a trace (TraceCsvOptions::max_file_bytes)");
  options.max_file_bytes = text.size();  // at the limit: read
  EXPECT_EQ(ReadTraceCsv(file.path(), options).time.size(), 100u);
  EXPECT_EQ(TraceCsvOptions{}.max_file_bytes, std::uintmax_t{2} << 30);
}

}  // namespace
}  // namespace wt
